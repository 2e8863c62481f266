#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

namespace rendezvous {

/// The YAML text of a tree built like Scenario::resolved: maps in block style with an
/// indent of 2, lists of scalars in flow style ("[1, 2]"), other lists in block style,
/// scalars tagged "tag:yaml.org,2002:str" double-quoted, other scalars plain, null as
/// "~". Byte for byte what yaml_text_by_emitter() writes; written straight into one
/// string, which takes well under a tenth of yaml-cpp's Emitter time on a 10^5-robot
/// scenario (bench/README.md session 12). Scalars and shapes outside what resolve()
/// writes (a plain scalar that is not a word or number, an empty map, a list directly in
/// a list) are left to the Emitter, for the scalar or for the whole tree.
std::string yaml_text(const YAML::Node& tree);

/// The same text through yaml-cpp's YAML::Emitter (the reference yaml_text() is tested
/// against, and its fallback).
std::string yaml_text_by_emitter(const YAML::Node& tree);

}  // namespace rendezvous
