#pragma once
// Writing scenario values as YAML in the form the readers (readers.h) accept back exactly: numbers in their
// shortest round-trip text, matrices as lists of rows (an empty one as {zeros: [rows, cols]}), vectors flat.
#include "dobcsim/config/config_node.h"
#include "dobcsim/config/readers.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <string>

namespace dobcsim::config {

inline void emit_matrix(YAML::Emitter& e, const Eigen::MatrixXd& m) {
  if (m.rows() == 0 || m.cols() == 0) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "zeros" << YAML::Value << YAML::Flow << YAML::BeginSeq << m.rows()
      << m.cols() << YAML::EndSeq << YAML::EndMap;
    return;
  }
  e << YAML::BeginSeq;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    e << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index c = 0; c < m.cols(); ++c) e << format_double(m(r, c));
    e << YAML::EndSeq;
  }
  e << YAML::EndSeq;
}

inline void emit_vector(YAML::Emitter& e, const Eigen::VectorXd& v) {
  e << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) e << format_double(v[i]);
  e << YAML::EndSeq;
}

/// A ConfigNode as it was written (scalars keep their text): user components' params go through unchanged.
inline void emit_node(YAML::Emitter& e, const ConfigNode& n) {
  switch (n.kind()) {
    case ConfigNode::Kind::Null: e << YAML::Null; break;
    case ConfigNode::Kind::Scalar: e << n.text(); break;
    case ConfigNode::Kind::Sequence:
      e << YAML::Flow << YAML::BeginSeq;
      for (const auto& item : n.items()) emit_node(e, item);
      e << YAML::EndSeq;
      break;
    case ConfigNode::Kind::Map:
      e << YAML::BeginMap;
      for (const auto& [k, v] : n.entries()) {
        e << YAML::Key << k << YAML::Value;
        emit_node(e, v);
      }
      e << YAML::EndMap;
      break;
  }
}

template <class T>
void kv(YAML::Emitter& e, const std::string& key, const T& value) {
  e << YAML::Key << key << YAML::Value << value;
}
inline void kvd(YAML::Emitter& e, const std::string& key, double value) { kv(e, key, format_double(value)); }
inline void kvm(YAML::Emitter& e, const std::string& key, const Eigen::MatrixXd& m) {
  e << YAML::Key << key << YAML::Value;
  emit_matrix(e, m);
}
inline void kvv(YAML::Emitter& e, const std::string& key, const Eigen::VectorXd& v) {
  e << YAML::Key << key << YAML::Value;
  emit_vector(e, v);
}
inline void kvn(YAML::Emitter& e, const std::string& key, const ConfigNode& n) {
  e << YAML::Key << key << YAML::Value;
  emit_node(e, n);
}

}  // namespace dobcsim::config
