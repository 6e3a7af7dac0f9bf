#include "viewsets/xml_dom.h"

#include <expat.h>

#include <climits>

#include "viewsets/pose_text.h"

namespace terrainfo::xml {

const Element* Element::Child(std::string_view child_name) const {
  for (const auto& c : children) {
    if (c->name == child_name) return c.get();
  }
  return nullptr;
}

std::vector<const Element*> Element::Children(std::string_view child_name) const {
  std::vector<const Element*> out;
  for (const auto& c : children) {
    if (c->name == child_name) out.push_back(c.get());
  }
  return out;
}

const std::string* Element::Attribute(std::string_view attribute) const {
  const auto it = attributes.find(std::string(attribute));
  return it == attributes.end() ? nullptr : &it->second;
}

namespace {

constexpr size_t kMaxDepth = 256;  // deeper nesting is not a camera file (and bounds recursion)

struct Builder {
  XML_Parser parser = nullptr;
  std::unique_ptr<Element> root;
  std::vector<Element*> stack;
  bool too_deep = false;
  bool has_dtd = false;
};

void OnStart(void* data, const XML_Char* name, const XML_Char** attrs) {
  auto* b = static_cast<Builder*>(data);
  if (b->stack.size() >= kMaxDepth) {
    b->too_deep = true;
    XML_StopParser(b->parser, XML_FALSE);
    return;
  }
  auto e = std::make_unique<Element>();
  e->name = name;
  e->line = static_cast<int>(XML_GetCurrentLineNumber(b->parser));
  for (size_t i = 0; attrs[i] && attrs[i + 1]; i += 2) e->attributes[attrs[i]] = attrs[i + 1];
  Element* raw = e.get();
  if (b->stack.empty()) {
    b->root = std::move(e);
  } else {
    b->stack.back()->children.push_back(std::move(e));
  }
  b->stack.push_back(raw);
}

void OnEnd(void* data, const XML_Char*) {
  auto* b = static_cast<Builder*>(data);
  if (!b->stack.empty()) b->stack.pop_back();
}

void OnText(void* data, const XML_Char* s, int len) {
  auto* b = static_cast<Builder*>(data);
  if (!b->stack.empty() && len > 0) b->stack.back()->text.append(s, static_cast<size_t>(len));
}

// Entity declarations open the door to entity expansion attacks; camera files have none.
void OnDoctype(void* data, const XML_Char*, const XML_Char*, const XML_Char*, int) {
  auto* b = static_cast<Builder*>(data);
  b->has_dtd = true;
  XML_StopParser(b->parser, XML_FALSE);
}

}  // namespace

std::unique_ptr<Element> Parse(std::string_view text, const std::string& source) {
  if (text.size() > static_cast<size_t>(INT_MAX)) poses::Fail(source, 0, "XML", "file too large");
  Builder b;
  b.parser = XML_ParserCreate("UTF-8");
  if (!b.parser) poses::Fail(source, 0, "XML", "cannot create an XML parser (out of memory)");
  XML_SetUserData(b.parser, &b);
  XML_SetElementHandler(b.parser, OnStart, OnEnd);
  XML_SetCharacterDataHandler(b.parser, OnText);
  XML_SetStartDoctypeDeclHandler(b.parser, OnDoctype);
  const XML_Status status =
      XML_Parse(b.parser, text.data(), static_cast<int>(text.size()), XML_TRUE);
  const int line = static_cast<int>(XML_GetCurrentLineNumber(b.parser));
  const XML_LChar* error = XML_ErrorString(XML_GetErrorCode(b.parser));  // null for "no error"
  const std::string message = error ? error : "malformed XML";
  XML_ParserFree(b.parser);
  if (b.too_deep) poses::Fail(source, line, "XML", "elements nested too deeply");
  if (b.has_dtd) poses::Fail(source, line, "XML", "document type declarations are not accepted");
  if (status != XML_STATUS_OK) poses::Fail(source, line, "XML", message);
  if (!b.root) poses::Fail(source, line, "XML", "no root element");
  return std::move(b.root);
}

}  // namespace terrainfo::xml
