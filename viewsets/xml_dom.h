#pragma once
// A small XML element tree (expat underneath) with the line of every element, for the Metashape
// reader: element names, attributes, text content. No namespaces, no DTDs (rejected).
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace terrainfo::xml {

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  // concatenated character data directly inside this element
  int line = 0;      // line of the start tag
  std::vector<std::unique_ptr<Element>> children;

  const Element* Child(std::string_view child_name) const;  // first child so named, or nullptr
  std::vector<const Element*> Children(std::string_view child_name) const;
  const std::string* Attribute(std::string_view attribute) const;  // nullptr when absent
};

// Parses a whole document; throws InputError "SOURCE:LINE: XML: what" for malformed XML.
std::unique_ptr<Element> Parse(std::string_view text, const std::string& source);

}  // namespace terrainfo::xml
