#include "rendezvous_deploy/ros2_schemas.hpp"

#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "rendezvous/error.hpp"

namespace rendezvous::deploy {

const std::map<std::string, std::string>& ros2_msg_definitions();  // generated

namespace {

bool primitive(const std::string& t) {
  static const std::set<std::string> kPrimitives{"bool",   "byte",  "char",   "float32", "float64",
                                                 "int8",   "uint8", "int16",  "uint16",  "int32",
                                                 "uint32", "int64", "uint64", "string",  "wstring"};
  return kPrimitives.count(t) > 0;
}

/// The "<package>/msg/<Name>" types a definition's fields use, in order.
std::vector<std::string> dependencies(const std::string& package, const std::string& text) {
  std::vector<std::string> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string type, name;
    if (!(words >> type >> name) || name.find('=') != std::string::npos) continue;  // blank, constant
    type = type.substr(0, type.find('['));   // arrays and sequences
    type = type.substr(0, type.find("<="));  // bounded strings
    if (primitive(type)) continue;
    const auto slash = type.find('/');
    out.push_back(slash == std::string::npos ? package + "/msg/" + type
                                             : type.substr(0, slash) + "/msg/" + type.substr(slash + 1));
  }
  return out;
}

const std::string& definition(const std::string& type) {
  const auto& defs = ros2_msg_definitions();
  const auto it = defs.find(type);
  require(it != defs.end(), "ros2msg schema: no definition of '", type, "'");
  return it->second;
}

void collect(const std::string& type, std::vector<std::string>& order, std::set<std::string>& seen) {
  const std::string package = type.substr(0, type.find('/'));
  for (const auto& dep : dependencies(package, definition(type))) {
    if (!seen.insert(dep).second) continue;
    order.push_back(dep);
    collect(dep, order, seen);
  }
}

}  // namespace

std::string ros2msg_schema(const std::string& type) {
  std::string out = definition(type);
  std::vector<std::string> order;
  std::set<std::string> seen{type};
  collect(type, order, seen);
  for (const auto& dep : order) {
    const auto slash = dep.find('/');
    out += "\n" + std::string(80, '=') + "\nMSG: " + dep.substr(0, slash) + "/" +
           dep.substr(dep.rfind('/') + 1) + "\n" + definition(dep);
  }
  return out;
}

}  // namespace rendezvous::deploy
