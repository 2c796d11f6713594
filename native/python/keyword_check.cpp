// pybind11 answers a call that fits no signature with "incompatible function arguments" and
// the repr of every argument (whole arrays), without saying what is wrong. The commonest
// mistakes, a misspelled keyword and a keyword-only argument passed by position, are named
// here instead: each public function, method and constructor is wrapped in a check of the
// call against the parameters of its signature (the first line of its docstring). pybind11
// has no hook on a failed overload resolution, so the check runs before every call; it costs
// one more dispatch.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bindings.hpp"

namespace coremorph {
namespace {

struct Parameters {
  std::vector<std::string> names;  // without self
  std::size_t positional = 0;      // how many come before the keyword-only marker
};

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(' '), e = s.find_last_not_of(' ');
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

/// The parameters of "name(a: T, *, b: U = d) -> R"; false when `doc` does not start so.
bool parse_signature(const std::string& doc, Parameters& out) {
  const std::string line = doc.substr(0, doc.find('\n'));
  const auto open = line.find('(');
  if (open == std::string::npos) return false;
  std::vector<std::string> pieces(1);
  int depth = 0;
  char quote = 0;
  for (std::size_t i = open + 1; i < line.size(); ++i) {
    const char c = line[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '(' || c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}' || (c == ')' && depth > 0)) {
      --depth;
    } else if (c == ')') {
      bool keyword_only = false;
      for (const std::string& raw : pieces) {
        const std::string p = trimmed(raw);
        if (p.empty() || p == "self" || p.rfind("self:", 0) == 0) continue;
        if (p == "*") {
          keyword_only = true;
          continue;
        }
        out.names.push_back(trimmed(p.substr(0, p.find_first_of(":="))));
        if (!keyword_only) ++out.positional;
      }
      return true;
    } else if (c == ',' && depth == 0) {
      pieces.emplace_back();
      continue;
    }
    pieces.back() += c;
  }
  return false;
}

std::string listed(const std::vector<std::string>& names, std::size_t from, std::size_t to) {
  std::string out;
  for (std::size_t i = from; i < to; ++i) out += (i > from ? ", " : "") + names[i];
  return out;
}

void check_call(const std::string& label, const Parameters& p, std::size_t positional, const py::kwargs& kwargs) {
  for (auto item : kwargs) {
    const std::string key = py::str(item.first);
    if (std::find(p.names.begin(), p.names.end(), key) != p.names.end()) continue;
    std::string msg = label + "() got an unexpected keyword argument '" + key + "'";
    py::list close = py::module_::import("difflib").attr("get_close_matches")(key, py::cast(p.names), 1);
    if (!close.empty()) msg += "; did you mean '" + close[0].cast<std::string>() + "'?";
    msg += p.names.empty() ? " (it takes no arguments)" : " (its parameters: " + listed(p.names, 0, p.names.size()) + ")";
    throw py::type_error(msg);
  }
  if (positional > p.positional) {
    std::string msg = label + "() takes " + std::to_string(p.positional) + " positional argument" +
                      (p.positional == 1 ? "" : "s") + " but " + std::to_string(positional) + " were given";
    if (p.names.size() > p.positional) msg += "; pass " + listed(p.names, p.positional, p.names.size()) + " by keyword";
    throw py::type_error(msg);
  }
}

void guard_function(py::module_& scope, const std::string& name, const std::string& prefix) {
  py::object fn = scope.attr(name.c_str());
  Parameters p;
  if (!parse_signature(py::str(fn.attr("__doc__")), p)) return;
  const std::string label = prefix + name, doc = py::str(fn.attr("__doc__"));
  py::options options;
  options.disable_function_signatures();  // the wrapper keeps the original's docstring, signature line included
  scope.attr(name.c_str()) = py::cpp_function(
      [fn, label, p](const py::args& args, const py::kwargs& kwargs) {
        check_call(label, p, args.size(), kwargs);
        return fn(*args, **kwargs);
      },
      py::name(name.c_str()), py::scope(scope), py::doc(doc.c_str()));
}

void guard_method(py::handle cls, const std::string& name) {
  py::object member = cls.attr("__dict__")[name.c_str()];
  py::object fn = py::reinterpret_borrow<py::object>(PyInstanceMethod_GET_FUNCTION(member.ptr()));
  Parameters p;
  if (!parse_signature(py::str(fn.attr("__doc__")), p)) return;
  const std::string type_name = py::str(cls.attr("__name__"));
  const std::string label = name == "__init__" ? type_name : type_name + "." + name, doc = py::str(fn.attr("__doc__"));
  py::options options;
  options.disable_function_signatures();
  py::setattr(cls, name.c_str(), py::cpp_function(
      [fn, label, p](const py::object& self, const py::args& args, const py::kwargs& kwargs) {
        check_call(label, p, args.size(), kwargs);
        return fn(self, *args, **kwargs);
      },
      py::name(name.c_str()), py::is_method(cls), py::doc(doc.c_str())));
}

void guard_scope(py::module_& scope, const std::string& prefix) {
  std::vector<std::string> functions, classes, modules;
  for (auto item : py::reinterpret_borrow<py::dict>(scope.attr("__dict__"))) {
    const std::string name = py::str(item.first);
    if (name[0] == '_') continue;
    if (PyCFunction_Check(item.second.ptr())) functions.push_back(name);
    else if (PyModule_Check(item.second.ptr())) modules.push_back(name);
    else if (py::isinstance<py::type>(item.second)) classes.push_back(name);
  }
  for (const std::string& name : functions) guard_function(scope, name, prefix);
  for (const std::string& name : classes) {
    py::object cls = scope.attr(name.c_str());
    py::object members = cls.attr("__dict__");  // a mappingproxy, not a dict
    std::vector<std::string> methods;
    for (py::handle key : members) {
      const std::string member = py::str(key);
      if ((member[0] != '_' || member == "__init__") && PyInstanceMethod_Check(members[key].ptr())) methods.push_back(member);
    }
    for (const std::string& member : methods) guard_method(cls, member);
  }
  for (const std::string& name : modules) {
    py::module_ sub = scope.attr(name.c_str());
    guard_scope(sub, prefix + name + ".");
  }
}

}  // namespace

void name_wrong_arguments(py::module_& m) { guard_scope(m, ""); }

}  // namespace coremorph
