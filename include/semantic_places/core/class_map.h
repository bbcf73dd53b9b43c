/**
 * @file class_map.h
 * @brief Renaming place classes before training or evaluation ("--class-map office=room,kitchen=room").
 *
 * Syntax of the command-line form: comma-separated pairs `source=target`; spaces around names and separators
 * are ignored; an empty string is the identity map. Names consist of letters, digits, '_' and '-'.
 * The YAML form is a mapping `{office: room, kitchen: room}` (flow or block style).
 * Rules (each violation is an error naming the offending pair):
 *  - a source may be listed once (listing the same pair twice is accepted);
 *  - mappings are applied once, not transitively, so a target may not also be the source of another pair
 *    (`a=b,b=c` is rejected as ambiguous; `x=x` is a harmless no-op);
 *  - "unlabelled" may be a target (this drops the class: it is left out of targetClasses()), never a source.
 * A name that is not listed maps to itself.
 */
#ifndef SEMANTIC_PLACES_CORE_CLASS_MAP_H
#define SEMANTIC_PLACES_CORE_CLASS_MAP_H

#include <map>
#include <string>
#include <vector>

namespace semantic_places
{
/// The class name of id 0, of unlisted ids and of scans without a place label.
inline constexpr char UNLABELLED_CLASS[] = "unlabelled";

/// A many-to-one renaming of class names.
class ClassMap
{
public:
  ClassMap() = default;

  /// Parses the comma form "a=b,c=d". Returns false with a reason in *error; *out is then unchanged.
  static bool parse(const std::string& spec, ClassMap* out, std::string* error);
  /// Parses the YAML form "{a: b, c: d}" (a YAML document whose root is a mapping, or empty).
  static bool parseYaml(const std::string& yaml_text, ClassMap* out, std::string* error);
  /// Reads the YAML form from a file; messages start with the path.
  static bool loadYamlFile(const std::string& path, ClassMap* out, std::string* error);
  /**
   * What a `--class-map` argument may be: the path of an existing .yaml / .yml file, an inline YAML mapping
   * (starting with '{'), or the comma form.
   */
  static bool fromArgument(const std::string& argument, ClassMap* out, std::string* error);

  /// Adds one pair, with the rules above.
  bool add(const std::string& source, const std::string& target, std::string* error);

  /// The target of name, or name itself when it is not listed.
  const std::string& apply(const std::string& name) const;

  /**
   * The target classes for a list of source classes: each name mapped, "unlabelled" dropped, duplicates
   * removed, in order of first appearance (pass the sources in a fixed order, e.g. by class id, to get a
   * reproducible class order).
   */
  std::vector<std::string> targetClasses(const std::vector<std::string>& source_classes) const;

  bool empty() const
  {
    return mapping_.empty();
  }
  const std::map<std::string, std::string>& mapping() const
  {
    return mapping_;
  }
  /// The comma form, sorted by source ("" when empty); parse(toString()) gives the same map.
  std::string toString() const;

private:
  std::map<std::string, std::string> mapping_;
};

/// True when name is a valid class name for a class map (letters, digits, '_' and '-', non-empty).
bool isValidClassName(const std::string& name);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_CLASS_MAP_H
