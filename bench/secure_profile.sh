#!/usr/bin/env bash
# Where a secure run's CPU goes: the distributed A4D DOBC run with DDS Security, every process sampled by perf
# (linux-perf; DWARF call graphs, so that calls through libcrypto, which has no frame pointers, are attributed),
# then each part's share of all samples, inclusive of what it calls:
#   - the receive-side and send-side protection (Fast DDS's SecurityManager decode/encode of submessages and payloads);
#   - AESGCMGMAC_Transform::compute_sessionkey, the HMAC-SHA256 that derives a session key (its EVP_PKEY and
#     EVP_DigestSign set-up);
#   - libcrypto as a whole, and the share of it that is the cipher itself (EVP_EncryptUpdate/DecryptUpdate);
#   - the kernel.
# Shares of one run, not times: the machine is shared. docs/benchmarks.md quotes them with their date.
# Usage: bench/secure_profile.sh [BIN_DIR] [SCENARIO]   (root, or kernel.perf_event_paranoid ≤ 1)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build/bin}
scenario=${2:-$root/scenarios/a4d/dobc.yaml}
command -v perf >/dev/null || { echo "secure_profile: perf is missing (apt-get install linux-perf)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
perf record -q -F 97 --call-graph dwarf,16384 -o "$out/perf.data" -- \
  "$bin/dobcsim-run" "$scenario" --out "$out/run" --domain 192 --no-plots -q --secure >"$out/run.log" 2>&1 ||
  { cat "$out/run.log" >&2; exit 1; }
perf report -i "$out/perf.data" --children --sort sym --stdio -g none 2>/dev/null >"$out/sym.txt"
perf report -i "$out/perf.data" --no-children --sort dso --stdio -g none 2>/dev/null >"$out/dso.txt"
python3 - "$out" <<'PY'
import json, re, sys
out = sys.argv[1]
sym = {}
for line in open(f"{out}/sym.txt", errors="replace"):
    m = re.match(r"\s*([\d.]+)%\s+([\d.]+)%\s+\[.\]\s+(.*)$", line)
    if m:
        sym.setdefault(m.group(3).strip(), float(m.group(1)))
dso = {}
for line in open(f"{out}/dso.txt", errors="replace"):
    m = re.match(r"\s*([\d.]+)%\s+(\S+)", line)
    if m:
        dso[m.group(2)] = float(m.group(1))
def incl(pattern):
    return max([v for k, v in sym.items() if re.search(pattern, k)] or [0.0])
rate = json.load(open(f"{out}/run/run.json"))["steps_per_second"]
rows = [
    ("SecurityManager::decode_rtps_submessage (receive, metadata)", incl(r"SecurityManager::decode_rtps_submessage$")),
    ("SecurityManager::encode_writer_submessage (send, metadata)", incl(r"SecurityManager::encode_writer_submessage$")),
    ("SecurityManager::encode/decode_serialized_payload (data)",
     incl(r"SecurityManager::encode_serialized_payload$") + incl(r"SecurityManager::decode_serialized_payload$")),
    ("AESGCMGMAC_Transform::compute_sessionkey (HMAC-SHA256 per key)", incl(r"compute_sessionkey$")),
    ("EVP_EncryptUpdate + EVP_DecryptUpdate (the cipher itself)", incl(r"^EVP_EncryptUpdate$") + incl(r"^EVP_DecryptUpdate$")),
    ("libcrypto.so.3 (self)", dso.get("libcrypto.so.3", 0.0)),
    ("libfastrtps (self)", sum(v for k, v in dso.items() if k.startswith("libfastrtps"))),
    ("kernel (self)", dso.get("[kernel.kallsyms]", 0.0)),
]
print(f"secure A4D DOBC run: {rate:,.0f} steps/s; share of all CPU samples (inclusive of callees unless 'self'):")
for name, v in rows:
    print(f"  {v:5.1f} %  {name}")
PY
