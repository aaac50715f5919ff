// wmr.Scenario: load_scenario / parse_scenario with the CLI's validation, read access to every
// key like a dict's (typed as the archives see them, params.h; each lookup builds fresh Python
// objects, so editing what it returns changes nothing) and to_yaml().
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "list.h"  // every controller: Scenario::Serialize
#include "module.h"
#include "scenario_yaml.h"

namespace wmrpy {

namespace {

// The fourth archive of params.h: every key of a Serialize into a Python dict, with the types
// the reader checks (number -> float, integer -> int, enum -> its name).
class DictWriter {
 public:
  explicit DictWriter(py::dict d) : d_(std::move(d)) {}
  void Num(const char* key, double& v, wmr::Range, const char* = "", const char* = "") { d_[key] = v; }
  void Int(const char* key, int& v, int, int, const char* = "", const char* = "") { d_[key] = v; }
  void Seed(const char* key, std::uint64_t& v, const char* = "") { d_[key] = v; }
  void Bool(const char* key, bool& v, const char* = "") { d_[key] = v; }
  void Str(const char* key, std::string& v, const char* = "") { d_[key] = v; }
  template <class E>
  void Enum(const char* key, E& v, const wmr::Names<E>& names, const char* = "") {
    for (const auto& [name, value] : names)
      if (value == v) d_[key] = name;
  }
  template <class T>
  void Section(const char* key, T& obj) {
    Map(key, [&](DictWriter& sub) { obj.Serialize(sub); });
  }
  template <class F>
  void Map(const char* key, F&& f) {
    DictWriter sub{py::dict()};
    f(sub);
    d_[key] = sub.d_;
  }
  template <class T, class F>
  void List(const char* key, std::vector<T>& v, F&& f) {
    py::list items;
    for (auto& item : v) {
      DictWriter sub{py::dict()};
      f(sub, item);
      items.append(sub.d_);
    }
    d_[key] = items;
  }
  void Points(const char* key, std::vector<std::array<double, 2>>& v, const char* = "") {
    py::list points;
    for (const auto& p : v) points.append(py::make_tuple(p[0], p[1]));
    d_[key] = points;
  }
  void Require(bool, const char*, const std::string&, const char* = "") {}

 private:
  py::dict d_;
};

py::dict ToDict(const wmr::Scenario& scenario) {
  wmr::Scenario s = scenario;  // Serialize takes non-const references
  py::dict d;
  DictWriter top(d);
  s.Serialize(top);
  return d;
}

// scenario["time.duration"], scenario["disturbances.0.start"], or a top-level key.
py::object Lookup(const wmr::Scenario& s, const std::string& key) {
  py::object node = ToDict(s);
  std::size_t from = 0;
  while (true) {
    const std::size_t dot = key.find('.', from);
    const std::string part = key.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    if (py::isinstance<py::dict>(node) && node.contains(py::str(part))) {
      node = node[py::str(part)];
    } else if (py::isinstance<py::list>(node) && !part.empty() && part.find_first_not_of("0123456789") == std::string::npos &&
               std::strtoul(part.c_str(), nullptr, 10) < py::len(node)) {
      node = node[py::int_(std::strtoul(part.c_str(), nullptr, 10))];
    } else {
      throw py::key_error(key);
    }
    if (dot == std::string::npos) return node;
    from = dot + 1;
  }
}

// The file's name made absolute against the current folder now: re-parses (runs that change
// plant or controller, with_sets) resolve a relative plant.model as the first parse did.
std::string AbsoluteNow(const std::string& file) {
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(file, ec);
  return ec ? file : abs.string();
}

// An override that sets plant.model, itself or the section that holds it.
bool SetsModel(const std::string& spec) {
  const std::string key = spec.substr(0, spec.find('='));
  return key == "plant.model" || key == "plant";
}

// A YAML double-quoted scalar.
std::string Quoted(const std::string& v) {
  std::string q = "\"";
  for (const unsigned char ch : v) {
    if (ch == '"' || ch == '\\') {
      q += '\\';
      q += static_cast<char>(ch);
    } else if (ch < 0x20 || ch == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", ch);
      q += hex;
    } else {
      q += static_cast<char>(ch);
    }
  }
  return q + "\"";
}

// Parses `text` as the file `base` names (absolute) with the overrides `parse`, and reports
// problems under the name as typed (`file`). `parse` is `sets` plus, when `pin` is set, the
// plant.model the first parse resolved, which problems name as the override it stands for.
ScenarioPtr Parse(std::string text, std::string file, std::string base, std::vector<std::string> sets,
                  const std::vector<std::string>& parse, const std::vector<std::string>& overlays,
                  const std::string& pin = "", const std::string& pinned_for = "") {
  auto p = std::make_shared<PyScenario>();
  try {
    p->s = wmr::ParseScenario(text, base, parse, overlays);
  } catch (const wmr::ConfigError& e) {
    if (base == file && pin.empty()) throw;
    std::vector<wmr::Problem> problems = e.problems();
    for (auto& q : problems)
      if (q.file == base) q.file = file;
      else if (!pin.empty() && q.file == "--set " + pin) q.file = "--set " + pinned_for;
    std::stable_sort(problems.begin(), problems.end(), [](const wmr::Problem& a, const wmr::Problem& b) {
      return a.file != b.file ? a.file < b.file : a.line < b.line;  // as ParseScenario orders them
    });
    throw wmr::ConfigError(problems);
  }
  p->text = std::move(text);
  p->file = std::move(file);
  p->base = std::move(base);
  p->sets = std::move(sets);
  for (const auto& o : overlays) p->overlays.push_back(AbsoluteNow(o));
  return p;
}

ScenarioPtr ParseNew(std::string text, std::string file, std::vector<std::string> sets,
                     const std::vector<std::string>& overlays = {}) {
  std::string base = AbsoluteNow(file);
  const std::vector<std::string> parse = sets;
  return Parse(std::move(text), std::move(file), std::move(base), std::move(sets), parse, overlays);
}

}  // namespace

std::string PathArg(const py::handle& v, const char* what) {
  const py::module_ os = py::module_::import("os");
  if (!py::isinstance<py::str>(v) && !py::isinstance<py::bytes>(v) && !py::hasattr(v, "__fspath__"))
    throw py::type_error(std::string(what) + " must be a path (str, bytes or os.PathLike), got " +
                         std::string(py::str(py::type::of(v).attr("__name__"))));
  return os.attr("fsencode")(os.attr("fspath")(v)).cast<std::string>();
}

py::str PathText(const std::string& s) {
  return py::reinterpret_steal<py::str>(PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "surrogateescape"));
}

py::str MessageText(const std::string& s) {
  return py::reinterpret_steal<py::str>(PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "backslashreplace"));
}

ScenarioPtr ScenarioArg(const py::handle& v) {
  if (py::isinstance<PyScenario>(v)) return v.cast<ScenarioPtr>();
  return LoadScenario(PathArg(v, "scenario"), {});
}

namespace {

// Pickled as its source, overrides, overlay files and the plant.model it resolved; unpickled by
// parsing them again (validated again, a relative plant.model kept as first resolved).
py::tuple PickleScenario(const PyScenario& p) {
  py::list sets, overlays;
  for (const auto& x : p.sets) sets.append(py::bytes(x));
  for (const auto& x : p.overlays) overlays.append(py::bytes(x));
  return py::make_tuple(py::bytes(p.text), py::bytes(p.file), py::bytes(p.base), sets, overlays,
                        py::bytes(p.s.plant.model));
}

ScenarioPtr UnpickleScenario(const py::tuple& t) {
  if (t.size() != 6) throw std::runtime_error("wmr.Scenario: not a pickled scenario");
  PyScenario p;
  p.text = t[0].cast<std::string>();
  p.file = t[1].cast<std::string>();
  p.base = t[2].cast<std::string>();
  for (const auto& x : t[3]) p.sets.push_back(x.cast<std::string>());
  for (const auto& x : t[4]) p.overlays.push_back(x.cast<std::string>());
  p.s.plant.model = t[5].cast<std::string>();
  return p.With({});
}

}  // namespace

std::shared_ptr<PyScenario> PyScenario::With(const std::vector<std::string>& more) const {
  std::vector<std::string> all = sets, parse = sets;
  // a relative plant.model from an override was resolved against the folder current then
  std::string pin, pinned_for;
  for (const auto& set : sets)
    if (SetsModel(set)) pinned_for = set;
  if (!pinned_for.empty() && !s.plant.model.empty()) {
    pin = "plant.model=" + Quoted(s.plant.model);
    parse.push_back(pin);
  }
  all.insert(all.end(), more.begin(), more.end());
  parse.insert(parse.end(), more.begin(), more.end());
  return Parse(text, file, base, std::move(all), parse, overlays, pin, pinned_for);
}

std::vector<std::string> SetsFrom(const py::handle& sets) {
  return py::module_::import("wmr").attr("_format_sets")(sets).cast<std::vector<std::string>>();
}

ScenarioPtr LoadScenario(const std::string& path, const std::vector<std::string>& sets,
                         const std::vector<std::string>& overlays) {
  return ParseNew(wmr::ReadConfigFile(path), path, sets, overlays);
}

void BindScenario(py::module_& m) {
  py::class_<PyScenario, ScenarioPtr>(m, "Scenario",
                                      "A validated, immutable scenario: every key read like a dict's (s['time'] "
                                      "gives a fresh nested dict, whose edits change nothing; s['time.duration'] "
                                      "for a dotted path), to_yaml(), with_sets() for a changed copy.")
      .def_property_readonly("name", [](const PyScenario& p) { return p.s.name; })
      .def_property_readonly("controller", [](const PyScenario& p) { return p.s.controller; })
      .def_property_readonly("plant", [](const PyScenario& p) { return p.s.plant.type; })
      .def_property_readonly("file", [](const PyScenario& p) { return PathText(p.file); }, "the file it was read from")
      .def_property_readonly("sets", [](const PyScenario& p) { return p.sets; }, "the overrides, KEY=VALUE")
      .def("to_yaml", [](const PyScenario& p) { return wmr::EmitScenario(p.s); },
           "to_yaml(self)\n--\n\nThe fully resolved scenario, as scenario.yaml and `wmr validate --print` write it.")
      .def("to_dict", [](const PyScenario& p) { return ToDict(p.s); }, "to_dict(self)\n--\n\nEvery key as a fresh nested dict.")
      .def("with_sets", [](const PyScenario& p, const py::object& sets) { return p.With(SetsFrom(sets)); },
           py::arg("sets"),
           "with_sets(self, sets)\n--\n\nA copy with more overrides ({key: value} or ['key=value']), validated "
           "again (raises wmr.ConfigError).")
      .def("__getitem__", [](const PyScenario& p, const std::string& key) { return Lookup(p.s, key); },
           "__getitem__(self, key)\n--\n\ns['time'] (a fresh dict) or s['time.duration'] (a dotted path); KeyError.")
      .def("get", [](const PyScenario& p, const std::string& key, py::object dflt) {
             try {
               return Lookup(p.s, key);
             } catch (const py::key_error&) {
               return dflt;
             }
           }, py::arg("key"), py::arg("default") = py::none(),
           "get(self, key, default=None)\n--\n\ns[key], or default when there is no such key.")
      .def("__contains__", [](const PyScenario& p, const std::string& key) {
        try {
          Lookup(p.s, key);
          return true;
        } catch (const py::key_error&) {
          return false;
        }
      }, "__contains__(self, key)\n--\n\n")
      .def("keys", [](const PyScenario& p) { return ToDict(p.s).attr("keys")(); }, "keys(self)\n--\n\n")
      .def("values", [](const PyScenario& p) { return ToDict(p.s).attr("values")(); }, "values(self)\n--\n\n")
      .def("items", [](const PyScenario& p) { return ToDict(p.s).attr("items")(); }, "items(self)\n--\n\n")
      .def("__iter__", [](const PyScenario& p) { return ToDict(p.s).attr("__iter__")(); }, "__iter__(self)\n--\n\n")
      .def("__len__", [](const PyScenario& p) { return py::len(ToDict(p.s)); }, "__len__(self)\n--\n\n")
      .def(py::pickle(&PickleScenario, &UnpickleScenario))
      .def("__repr__", [](const PyScenario& p) {
        return MessageText("<wmr.Scenario '" + p.s.name + "' from " + p.file + ": controller " + p.s.controller +
                           ", plant " + p.s.plant.type + ">");
      });

  m.def("load_scenario",
        [](const py::object& path, const py::object& sets, const py::object& overlays) {
          std::vector<std::string> files;
          if (!overlays.is_none())
            for (const auto& o : overlays) files.push_back(PathArg(o, "overlays"));
          return LoadScenario(PathArg(path, "path"), SetsFrom(sets), files);
        },
        py::arg("path"), py::arg("sets") = py::none(), py::arg("overlays") = py::none(),
        "load_scenario(path, sets=None, overlays=None)\n--\n\n"
        "Loads and validates a scenario file like `wmr validate`; sets: {key: value} or ['key=value'] as --set; "
        "overlays: YAML files merged over it before the sets, in order, as --overlay. Raises wmr.ConfigError "
        "listing every problem.");
  m.def("parse_scenario",
        [](const std::string& text, const std::string& file, const py::object& sets) {
          return ParseNew(text, file, SetsFrom(sets));
        },
        py::arg("text"), py::arg("file") = "<string>", py::arg("sets") = py::none(),
        "parse_scenario(text, file='<string>', sets=None)\n--\n\nThe same as load_scenario from YAML text; `file` names it in messages and resolves a relative plant.model.");
}

}  // namespace wmrpy
