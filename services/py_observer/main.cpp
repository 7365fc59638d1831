// dobcsim-py-observer: an observer written in Python, as an observer of the distributed loop (the runner starts it
// for `observers.NAME.component: python:OBS.py`; the script's contract is in python_observer.cpp; see --help).
#include "python_common.h"

int main(int argc, char** argv) { return dobcsim::python::python_main(argc, argv, dobcsim::runtime::Role::Observer); }
