#include "graph/spy/echo.hpp"

#include <charconv>
#include <cmath>
#include <tuple>

#include "idl/msgs/serialize.hpp"

namespace ptg::spy {

namespace {

template <class... T>
std::optional<msgs::Value> decode_one_of(std::string_view name, std::span<const std::byte> cdr,
                                         std::tuple<T...>* /*types*/) {
  std::optional<msgs::Value> out;
  const auto attempt = [&]<class M>(M* /*type*/) {
    if (out || msgs::type_name<M>() != name) return;
    M m;
    msgs::deserialize(cdr, m);
    out = msgs::to_value(m);
  };
  (attempt(static_cast<T*>(nullptr)), ...);
  return out;
}

template <class... T>
bool one_of(std::string_view name, std::tuple<T...>* /*types*/) {
  return ((msgs::type_name<T>() == name) || ...);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

bool number_of(std::string_view text, double& out) {
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && p == text.data() + text.size() && !text.empty();
}

}  // namespace

std::optional<msgs::Value> decode_catalog(std::string_view type_name,
                                          std::span<const std::byte> cdr) {
  return decode_one_of(type_name, cdr, static_cast<msgs::reflect::TopicTypes*>(nullptr));
}

bool in_catalog(std::string_view type_name) {
  return one_of(type_name, static_cast<msgs::reflect::TopicTypes*>(nullptr));
}

std::optional<SampleFilter> SampleFilter::parse(std::string_view expression, std::string& error) {
  SampleFilter f;
  while (!expression.empty()) {
    const auto and_at = expression.find("&&");
    const std::string_view part = trim(expression.substr(0, and_at));
    expression =
        and_at == std::string_view::npos ? std::string_view{} : expression.substr(and_at + 2);
    static constexpr std::array<std::pair<std::string_view, Op>, 6> kOps{{{"==", Op::kEq},
                                                                          {"!=", Op::kNe},
                                                                          {"<=", Op::kLe},
                                                                          {">=", Op::kGe},
                                                                          {"<", Op::kLt},
                                                                          {">", Op::kGt}}};
    Condition c;
    bool found = false;
    for (const auto& [text, op] : kOps) {
      const auto at = part.find(text);
      if (at == std::string_view::npos) continue;
      c.path = trim(part.substr(0, at));
      c.op = op;
      std::string_view literal = trim(part.substr(at + text.size()));
      if (literal.size() >= 2 && (literal.front() == '"' || literal.front() == '\'') &&
          literal.back() == literal.front()) {
        literal = literal.substr(1, literal.size() - 2);
      }
      c.literal = literal;
      found = true;
      break;
    }
    if (!found || c.path.empty() || c.literal.empty()) {
      error = "filter condition '" + std::string(part) +
              "': expected PATH OP VALUE, OP one of == != < <= > >= (like 'items[*].confidence > "
              "0.5')";
      return std::nullopt;
    }
    f.conditions_.push_back(std::move(c));
  }
  if (f.conditions_.empty()) {
    error = "empty filter";
    return std::nullopt;
  }
  return f;
}

bool SampleFilter::matches(const msgs::Value& sample, std::string& error) const {
  for (const auto& c : conditions_) {
    const auto values = msgs::select(sample, c.path, error);
    if (!error.empty()) return false;
    bool any = false;
    for (const auto* v : values) {
      double a = 0;
      double b = 0;
      int order = 0;  // -1, 0, 1
      bool comparable = true;
      if (v->as_number(a) && number_of(c.literal, b)) {
        order = a < b ? -1 : a > b ? 1 : 0;
      } else if (v->kind == msgs::Value::Kind::kBool &&
                 (c.literal == "true" || c.literal == "false")) {
        order = v->flag == (c.literal == "true") ? 0 : 1;
      } else if (v->kind == msgs::Value::Kind::kText) {
        order = v->text < c.literal ? -1 : v->text > c.literal ? 1 : 0;
      } else {
        comparable = false;
      }
      if (!comparable) continue;
      switch (c.op) {
        case Op::kEq:
          any = any || order == 0;
          break;
        case Op::kNe:
          any = any || order != 0;
          break;
        case Op::kLt:
          any = any || order < 0;
          break;
        case Op::kLe:
          any = any || order <= 0;
          break;
        case Op::kGt:
          any = any || order > 0;
          break;
        case Op::kGe:
          any = any || order >= 0;
          break;
      }
    }
    if (!any) return false;
  }
  return true;
}

}  // namespace ptg::spy
