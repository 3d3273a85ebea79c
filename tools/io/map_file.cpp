#include "tools/io/map_file.h"

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "tools/io/input_error.h"
#include "tools/io/output.h"

namespace rfekit::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kFormat = "rfekit map 1";

// --- HDF5 helpers: every call checked; handles closed by RAII ---------------------------------

class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5: " + what + " failed");
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void Check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

void SilenceHdf5() {
  static const bool silenced = [] { return H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0; }();
  (void)silenced;
}

Handle StringType() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  Check(H5Tset_size(t.get(), H5T_VARIABLE), "string size");
  Check(H5Tset_cset(t.get(), H5T_CSET_UTF8), "string charset");
  return t;
}

Handle Group(hid_t parent, const std::string& name) {
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                H5Gclose, "creating group " + name);
}

void WriteData(hid_t parent, const std::string& name, hid_t file_type, hid_t memory_type,
               const std::vector<hsize_t>& dims, const void* data) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               "dataspace of " + name);
  Handle set(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose, "creating dataset " + name);
  if (dims.empty() || dims[0] * (dims.size() > 1 ? dims[1] : 1) > 0) {
    Check(H5Dwrite(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + name);
  }
}

void WriteDoubles(hid_t parent, const std::string& name, const std::vector<double>& v,
                  std::vector<hsize_t> dims = {}) {
  if (dims.empty()) dims = {v.size()};
  WriteData(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, v.data());
}

void WriteInts(hid_t parent, const std::string& name, const std::vector<std::int32_t>& v,
               std::vector<hsize_t> dims = {}) {
  if (dims.empty()) dims = {v.size()};
  WriteData(parent, name, H5T_STD_I32LE, H5T_NATIVE_INT32, dims, v.data());
}

void WriteFlags(hid_t parent, const std::string& name, const std::vector<std::int8_t>& v,
                std::vector<hsize_t> dims = {}) {
  if (dims.empty()) dims = {v.size()};
  WriteData(parent, name, H5T_STD_I8LE, H5T_NATIVE_INT8, dims, v.data());
}

void WriteStrings(hid_t parent, const std::string& name, const std::vector<std::string>& v) {
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  const Handle type = StringType();
  WriteData(parent, name, type.get(), type.get(), {v.size()}, p.data());
}

void WriteAttribute(hid_t object, const std::string& name, const std::string& value) {
  const Handle type = StringType();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar dataspace");
  Handle a(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose, "creating attribute " + name);
  const char* p = value.c_str();
  Check(H5Awrite(a.get(), type.get(), &p), "writing attribute " + name);
}

// Reading: errors name the file and the dataset.
class Reader {
 public:
  Reader(std::string source, hid_t file) : source_(std::move(source)), file_(file) {}

  [[noreturn]] void Fail(const std::string& name, const std::string& found) const {
    throw InputError(source_, 0, 0, name, "a map file written by rfekit map build (docs/map.md)",
                     found);
  }
  bool Exists(const std::string& name) const {
    // Each part of the path must exist before the next is asked for.
    std::string part;
    std::istringstream in(name);
    std::string path;
    while (std::getline(in, part, '/')) {
      path += (path.empty() ? "" : "/") + part;
      if (H5Lexists(file_, path.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return true;
  }
  // The dataset's dims; fails unless it exists with `rank` dimensions.
  std::vector<hsize_t> Dims(const std::string& name, int rank) const {
    if (!Exists(name)) Fail(name, "no dataset " + name);
    Handle set(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose, "opening " + name);
    Handle space(H5Dget_space(set.get()), H5Sclose, "dataspace of " + name);
    const int r = H5Sget_simple_extent_ndims(space.get());
    if (r != rank) Fail(name, std::to_string(r) + " dimensions, not " + std::to_string(rank));
    std::vector<hsize_t> dims(rank);
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    return dims;
  }
  template <typename T>
  std::vector<T> Read(const std::string& name, hid_t memory_type, std::vector<hsize_t> expected) const {
    const std::vector<hsize_t> dims = Dims(name, static_cast<int>(expected.size()));
    size_t n = 1;
    for (size_t i = 0; i < dims.size(); ++i) {
      if (dims[i] != expected[i]) {
        Fail(name, "dimension " + std::to_string(i) + " of size " + std::to_string(dims[i]) +
                       ", expected " + std::to_string(expected[i]));
      }
      n *= dims[i];
    }
    std::vector<T> v(n);
    Handle set(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose, "opening " + name);
    if (n > 0 && H5Dread(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
      Fail(name, "a dataset that cannot be read as numbers");
    }
    return v;
  }
  std::vector<double> Doubles(const std::string& name, std::vector<hsize_t> dims) const {
    return Read<double>(name, H5T_NATIVE_DOUBLE, std::move(dims));
  }
  std::vector<std::int32_t> Ints(const std::string& name, std::vector<hsize_t> dims) const {
    return Read<std::int32_t>(name, H5T_NATIVE_INT32, std::move(dims));
  }
  std::vector<std::int8_t> Flags(const std::string& name, std::vector<hsize_t> dims) const {
    return Read<std::int8_t>(name, H5T_NATIVE_INT8, std::move(dims));
  }
  std::vector<std::string> Strings(const std::string& name) const {
    const std::vector<hsize_t> dims = Dims(name, 1);
    Handle set(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose, "opening " + name);
    const Handle type = StringType();
    std::vector<char*> p(dims[0], nullptr);
    if (dims[0] > 0 && H5Dread(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0) {
      Fail(name, "a dataset that cannot be read as strings");
    }
    std::vector<std::string> v;
    for (char* s : p) v.emplace_back(s == nullptr ? "" : s);
    if (dims[0] > 0) {
      Handle space(H5Dget_space(set.get()), H5Sclose, "dataspace of " + name);
      H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, p.data());
    }
    return v;
  }
  std::string Attribute(const std::string& name) const {
    if (H5Aexists(file_, name.c_str()) <= 0) Fail(name, "no attribute " + name + " on /");
    Handle a(H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose, "opening attribute " + name);
    const Handle type = StringType();
    char* p = nullptr;
    if (H5Aread(a.get(), type.get(), &p) < 0) Fail(name, "an attribute that is not a string");
    std::string v = p == nullptr ? "" : p;
    H5free_memory(p);
    return v;
  }

 private:
  std::string source_;
  hid_t file_;
};

std::vector<std::int8_t> FlagsOf(const std::vector<study::MapNodeResult>& nodes,
                                 bool study::MapNodeResult::*field) {
  std::vector<std::int8_t> v;
  for (const auto& n : nodes) v.push_back(n.*field ? 1 : 0);
  return v;
}

std::vector<double> DoublesOf(const std::vector<study::MapNodeResult>& nodes,
                              double study::MapNodeResult::*field) {
  std::vector<double> v;
  for (const auto& n : nodes) v.push_back(n.*field);
  return v;
}

// --- JSON of a node -----------------------------------------------------------------------------

nlohmann::json Real(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
double RealOf(const nlohmann::json& j) { return j.is_null() ? kNaN : j.get<double>(); }
nlohmann::json Reals(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(Real(v[i]));
  return a;
}
Eigen::VectorXd RealsOf(const nlohmann::json& a) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(a.size()));
  for (size_t i = 0; i < a.size(); ++i) v[static_cast<Eigen::Index>(i)] = RealOf(a[i]);
  return v;
}

std::string NodeFileName(std::int64_t node) {
  char name[40];
  std::snprintf(name, sizeof(name), "node-%08lld.json", static_cast<long long>(node));
  return name;
}

}  // namespace

void WriteMapFile(const std::filesystem::path& path, const MapContents& c) {
  SilenceHdf5();
  const study::MapGrid& grid = c.grid;
  const auto nodes = static_cast<hsize_t>(c.nodes.size());
  const auto axes = static_cast<hsize_t>(grid.axes.size());
  const auto decision = static_cast<hsize_t>(c.layout.time.size());
  const auto constraints = static_cast<hsize_t>(c.layout.constraint_names.size());
  if (nodes != static_cast<hsize_t>(grid.NodeCount())) {
    throw std::logic_error("WriteMapFile: " + std::to_string(nodes) + " node results for a grid of " +
                           std::to_string(grid.NodeCount()) + " nodes");
  }
  if (path.has_parent_path()) EnsureDirectory(path.parent_path());
  const std::filesystem::path temporary = TemporaryPathFor(path);
  PendingTemporary guard(temporary);
  try {
    Handle file(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                "creating " + temporary.string());
    const hid_t f = file.get();
    WriteAttribute(f, "format", kFormat);
    WriteAttribute(f, "rfekit_version", c.rfekit_version);
    WriteAttribute(f, "created", c.created);
    WriteAttribute(f, "kind", c.layout.kind);
    WriteAttribute(f, "variant", c.layout.variant);
    WriteAttribute(f, "objective_name", c.layout.objective_name);
    WriteAttribute(f, "model_source", c.model_source);
    WriteAttribute(f, "model_text", c.model_text);
    WriteAttribute(f, "model_hash", c.model_hash);
    WriteAttribute(f, "options", c.options.dump());
    WriteAttribute(f, "settings_hash", c.settings_hash);
    WriteAttribute(f, "verified", c.verified ? "true" : "false");

    {
      const Handle g = Group(f, "axes");
      std::vector<std::string> names;
      std::vector<std::int8_t> periodic;
      std::vector<double> period;
      std::vector<std::int32_t> sizes;
      for (const auto& a : grid.axes) {
        names.push_back(a.key);
        periodic.push_back(a.periodic ? 1 : 0);
        period.push_back(a.period);
        sizes.push_back(static_cast<std::int32_t>(a.values.size()));
      }
      WriteStrings(g.get(), "names", names);
      WriteFlags(g.get(), "periodic", periodic);
      WriteDoubles(g.get(), "period", period);
      WriteInts(g.get(), "shape", sizes);
      const Handle values = Group(g.get(), "values");
      for (const auto& a : grid.axes) WriteDoubles(values.get(), a.key, a.values);
    }
    {
      const Handle g = Group(f, "decision");
      std::vector<std::int32_t> channel(c.layout.channel_of.begin(), c.layout.channel_of.end());
      WriteStrings(g.get(), "channel_names", c.layout.channel_names);
      WriteStrings(g.get(), "channel_units", c.layout.channel_units);
      WriteInts(g.get(), "channel", channel);
      WriteDoubles(g.get(), "time", c.layout.time);
    }
    {
      const Handle g = Group(f, "constraints");
      WriteStrings(g.get(), "names", c.layout.constraint_names);
      WriteStrings(g.get(), "units", c.layout.constraint_units);
    }
    {
      const Handle g = Group(f, "nodes");
      std::vector<double> point, x, cv, cl;
      std::vector<std::int32_t> index, evaluations;
      std::vector<std::int8_t> satisfied;
      std::vector<std::string> messages;
      for (const auto& n : c.nodes) {
        for (const double v : grid.Point(n.node)) point.push_back(v);
        for (const int i : grid.Index(n.node)) index.push_back(i);
        for (Eigen::Index i = 0; i < n.decision.size(); ++i) x.push_back(n.decision[i]);
        for (Eigen::Index i = 0; i < n.constraint_values.size(); ++i) {
          cv.push_back(n.constraint_values[i]);
          cl.push_back(n.constraint_limits[i]);
          satisfied.push_back(n.constraint_satisfied[i]);
        }
        evaluations.push_back(n.evaluations);
        messages.push_back(n.message);
        if (static_cast<hsize_t>(n.decision.size()) != decision ||
            static_cast<hsize_t>(n.constraint_values.size()) != constraints) {
          throw std::logic_error("WriteMapFile: node " + std::to_string(n.node) +
                                 " does not fit the map's decision or constraint layout");
        }
      }
      WriteDoubles(g.get(), "point", point, {nodes, axes});
      WriteInts(g.get(), "index", index, {nodes, axes});
      WriteDoubles(g.get(), "decision", x, {nodes, decision});
      WriteDoubles(g.get(), "objective_initial", DoublesOf(c.nodes, &study::MapNodeResult::objective_initial));
      WriteDoubles(g.get(), "objective_optimal", DoublesOf(c.nodes, &study::MapNodeResult::objective_optimal));
      WriteFlags(g.get(), "ok", FlagsOf(c.nodes, &study::MapNodeResult::ok));
      WriteFlags(g.get(), "feasible", FlagsOf(c.nodes, &study::MapNodeResult::feasible));
      WriteDoubles(g.get(), "constraint_values", cv, {nodes, constraints});
      WriteDoubles(g.get(), "constraint_limits", cl, {nodes, constraints});
      WriteFlags(g.get(), "constraint_satisfied", satisfied, {nodes, constraints});
      WriteInts(g.get(), "evaluations", evaluations);
      WriteStrings(g.get(), "message", messages);
      if (c.verified) {
        WriteDoubles(g.get(), "verification_objective",
                     DoublesOf(c.nodes, &study::MapNodeResult::verification_objective));
        WriteDoubles(g.get(), "verification_relative_difference",
                     DoublesOf(c.nodes, &study::MapNodeResult::relative_difference));
        WriteFlags(g.get(), "verification_feasible",
                   FlagsOf(c.nodes, &study::MapNodeResult::verification_feasible));
      }
    }
    {
      // Machine-dependent: kept apart from /nodes, whose numbers never depend on scheduling.
      const Handle g = Group(f, "timing");
      WriteDoubles(g.get(), "node_seconds", DoublesOf(c.nodes, &study::MapNodeResult::wall_seconds));
    }
    Check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flushing " + temporary.string());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw std::runtime_error("cannot write " + path.string() + ": rename failed");
  }
}

MapContents ReadMapFile(const std::filesystem::path& path) {
  SilenceHdf5();
  const std::string source = path.string();
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(source, 0, 0, {}, "a map file (HDF5) written by rfekit map build", "no such file");
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    throw InputError(source, 0, 0, {}, "a map file (HDF5) written by rfekit map build",
                     "a file that is not HDF5");
  }
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "opening " + source);
  const Reader r(source, file.get());
  if (r.Attribute("format") != kFormat) r.Fail("format", "format '" + r.Attribute("format") + "'");
  MapContents c;
  c.rfekit_version = r.Attribute("rfekit_version");
  c.created = r.Attribute("created");
  c.layout.kind = r.Attribute("kind");
  c.layout.variant = r.Attribute("variant");
  c.layout.objective_name = r.Attribute("objective_name");
  c.model_source = r.Attribute("model_source");
  c.model_text = r.Attribute("model_text");
  c.model_hash = r.Attribute("model_hash");
  c.settings_hash = r.Attribute("settings_hash");
  c.verified = r.Attribute("verified") == "true";
  try {
    c.options = nlohmann::json::parse(r.Attribute("options"));
  } catch (const nlohmann::json::exception&) {
    r.Fail("options", "an options attribute that is not JSON");
  }

  const std::vector<std::string> names = r.Strings("axes/names");
  const auto axes = static_cast<hsize_t>(names.size());
  const std::vector<std::int8_t> periodic = r.Flags("axes/periodic", {axes});
  const std::vector<double> period = r.Doubles("axes/period", {axes});
  for (hsize_t i = 0; i < axes; ++i) {
    const std::string set = "axes/values/" + names[i];
    study::MapAxis a;
    a.key = names[i];
    a.values = r.Doubles(set, {r.Dims(set, 1)[0]});
    a.periodic = periodic[i] != 0;
    a.period = period[i];
    c.grid.axes.push_back(std::move(a));
  }
  std::string error;
  if (!c.grid.IsValid(&error)) r.Fail("axes", error);

  c.layout.channel_names = r.Strings("decision/channel_names");
  c.layout.channel_units = r.Strings("decision/channel_units");
  const hsize_t decision = r.Dims("decision/time", 1)[0];
  c.layout.time = r.Doubles("decision/time", {decision});
  for (const auto k : r.Ints("decision/channel", {decision})) c.layout.channel_of.push_back(k);
  c.layout.constraint_names = r.Strings("constraints/names");
  c.layout.constraint_units = r.Strings("constraints/units");
  const auto constraints = static_cast<hsize_t>(c.layout.constraint_names.size());

  const auto nodes = static_cast<hsize_t>(c.grid.NodeCount());
  const auto x = r.Doubles("nodes/decision", {nodes, decision});
  const auto initial = r.Doubles("nodes/objective_initial", {nodes});
  const auto optimal = r.Doubles("nodes/objective_optimal", {nodes});
  const auto ok = r.Flags("nodes/ok", {nodes});
  const auto feasible = r.Flags("nodes/feasible", {nodes});
  const auto cv = r.Doubles("nodes/constraint_values", {nodes, constraints});
  const auto cl = r.Doubles("nodes/constraint_limits", {nodes, constraints});
  const auto cs = r.Flags("nodes/constraint_satisfied", {nodes, constraints});
  const auto evaluations = r.Ints("nodes/evaluations", {nodes});
  const auto messages = r.Strings("nodes/message");
  if (messages.size() != nodes) r.Fail("nodes/message", "a size other than the grid's");
  const auto seconds = r.Doubles("timing/node_seconds", {nodes});
  std::vector<double> vo, vd;
  std::vector<std::int8_t> vf;
  if (c.verified) {
    vo = r.Doubles("nodes/verification_objective", {nodes});
    vd = r.Doubles("nodes/verification_relative_difference", {nodes});
    vf = r.Flags("nodes/verification_feasible", {nodes});
  }
  for (hsize_t n = 0; n < nodes; ++n) {
    study::MapNodeResult m;
    m.node = static_cast<std::int64_t>(n);
    m.ok = ok[n] != 0;
    m.message = messages[n];
    m.decision = Eigen::Map<const Eigen::VectorXd>(x.data() + n * decision, static_cast<Eigen::Index>(decision));
    m.objective_initial = initial[n];
    m.objective_optimal = optimal[n];
    m.feasible = feasible[n] != 0;
    m.constraint_values = Eigen::Map<const Eigen::VectorXd>(cv.data() + n * constraints, static_cast<Eigen::Index>(constraints));
    m.constraint_limits = Eigen::Map<const Eigen::VectorXd>(cl.data() + n * constraints, static_cast<Eigen::Index>(constraints));
    m.constraint_satisfied.assign(cs.begin() + n * constraints, cs.begin() + (n + 1) * constraints);
    m.evaluations = evaluations[n];
    m.verified = c.verified;
    m.verification_objective = c.verified ? vo[n] : kNaN;
    m.relative_difference = c.verified ? vd[n] : kNaN;
    m.verification_feasible = c.verified && vf[n] != 0;
    m.wall_seconds = seconds[n];
    c.nodes.push_back(std::move(m));
  }
  return c;
}

std::filesystem::path NodeStoreFolder(const std::filesystem::path& map_path) {
  return map_path.string() + ".nodes";
}

void PrepareNodeStore(const std::filesystem::path& folder, const std::string& settings_hash,
                      const nlohmann::json& settings, bool resume) {
  const std::filesystem::path file = folder / "settings.json";
  if (resume && std::filesystem::exists(file)) {
    std::ifstream in(file);
    nlohmann::json stored;
    try {
      stored = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception&) {
      throw InputError(file.string(), 0, 0, "settings_hash", "the settings of a map build", "unreadable JSON");
    }
    const std::string hash = stored.value("settings_hash", std::string());
    if (hash != settings_hash) {
      throw InputError(file.string(), 0, 0, "settings_hash",
                       "the settings of this build (hash " + settings_hash + ")",
                       "a build with other settings (hash " + hash + ")",
                       "the model, the axes and the options must be those of the interrupted "
                       "build; without --resume the build starts afresh");
    }
    return;
  }
  std::error_code error;
  std::filesystem::remove_all(folder, error);
  if (error) throw std::runtime_error("cannot remove " + folder.string() + ": " + error.message());
  EnsureDirectory(folder);
  nlohmann::json j = settings;
  j["settings_hash"] = settings_hash;
  WriteJsonAtomically(file, j);
}

nlohmann::json NodeJson(const study::MapNodeResult& n, const study::MapDecisionLayout& l) {
  nlohmann::json j;
  j["node"] = n.node;
  j["ok"] = n.ok;
  j["message"] = n.message;
  j["decision"] = Reals(n.decision);
  j["objective_initial"] = Real(n.objective_initial);
  j["objective_optimal"] = Real(n.objective_optimal);
  j["feasible"] = n.feasible;
  j["constraint_values"] = Reals(n.constraint_values);
  j["constraint_limits"] = Reals(n.constraint_limits);
  std::vector<int> satisfied(n.constraint_satisfied.begin(), n.constraint_satisfied.end());
  j["constraint_satisfied"] = satisfied;
  j["evaluations"] = n.evaluations;
  j["verified"] = n.verified;
  j["verification_objective"] = Real(n.verification_objective);
  j["relative_difference"] = Real(n.relative_difference);
  j["verification_feasible"] = n.verification_feasible;
  j["wall_seconds"] = n.wall_seconds;
  j["layout"] = {{"kind", l.kind},
                 {"variant", l.variant},
                 {"channel_names", l.channel_names},
                 {"channel_units", l.channel_units},
                 {"channel_of", l.channel_of},
                 {"time", l.time},
                 {"constraint_names", l.constraint_names},
                 {"constraint_units", l.constraint_units},
                 {"objective_name", l.objective_name}};
  return j;
}

study::MapNodeResult NodeFromJson(const nlohmann::json& j, study::MapDecisionLayout* layout) {
  try {
    study::MapNodeResult n;
    n.node = j.at("node").get<std::int64_t>();
    n.ok = j.at("ok").get<bool>();
    n.message = j.at("message").get<std::string>();
    n.decision = RealsOf(j.at("decision"));
    n.objective_initial = RealOf(j.at("objective_initial"));
    n.objective_optimal = RealOf(j.at("objective_optimal"));
    n.feasible = j.at("feasible").get<bool>();
    n.constraint_values = RealsOf(j.at("constraint_values"));
    n.constraint_limits = RealsOf(j.at("constraint_limits"));
    for (const int s : j.at("constraint_satisfied").get<std::vector<int>>()) {
      n.constraint_satisfied.push_back(static_cast<char>(s));
    }
    n.evaluations = j.at("evaluations").get<int>();
    n.verified = j.at("verified").get<bool>();
    n.verification_objective = RealOf(j.at("verification_objective"));
    n.relative_difference = RealOf(j.at("relative_difference"));
    n.verification_feasible = j.at("verification_feasible").get<bool>();
    n.wall_seconds = j.at("wall_seconds").get<double>();
    if (layout != nullptr) {
      const nlohmann::json& l = j.at("layout");
      layout->kind = l.at("kind").get<std::string>();
      layout->variant = l.at("variant").get<std::string>();
      layout->channel_names = l.at("channel_names").get<std::vector<std::string>>();
      layout->channel_units = l.at("channel_units").get<std::vector<std::string>>();
      layout->channel_of = l.at("channel_of").get<std::vector<int>>();
      layout->time = l.at("time").get<std::vector<double>>();
      layout->constraint_names = l.at("constraint_names").get<std::vector<std::string>>();
      layout->constraint_units = l.at("constraint_units").get<std::vector<std::string>>();
      layout->objective_name = l.at("objective_name").get<std::string>();
    }
    return n;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("a map node record is malformed: ") + e.what());
  }
}

void WriteNodeFile(const std::filesystem::path& folder, const std::string& settings_hash,
                   const study::MapNodeResult& node, const study::MapDecisionLayout& layout) {
  nlohmann::json j = NodeJson(node, layout);
  j["settings_hash"] = settings_hash;
  WriteFileAtomically(folder / NodeFileName(node.node), j.dump() + "\n");
}

std::map<std::int64_t, study::MapNodeResult> ReadNodeStore(
    const std::filesystem::path& folder, const std::string& settings_hash,
    std::int64_t node_count, std::map<std::int64_t, study::MapDecisionLayout>* layouts) {
  std::map<std::int64_t, study::MapNodeResult> nodes;
  if (!std::filesystem::is_directory(folder)) return nodes;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    // Only finished files: temporaries start with '.' (output.h).
    if (name.rfind("node-", 0) != 0 || entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception&) {
      throw InputError(entry.path().string(), 0, 0, {}, "a node record of a map build", "unreadable JSON");
    }
    if (j.value("settings_hash", std::string()) != settings_hash) {
      throw InputError(entry.path().string(), 0, 0, "settings_hash",
                       "a node of this build (hash " + settings_hash + ")",
                       "a node of a build with other settings");
    }
    study::MapDecisionLayout layout;
    study::MapNodeResult n;
    try {
      n = NodeFromJson(j, &layout);
    } catch (const std::runtime_error& e) {
      throw InputError(entry.path().string(), 0, 0, {}, "a node record of a map build", e.what());
    }
    if (n.node < 0 || n.node >= node_count) {
      throw InputError(entry.path().string(), 0, 0, "node",
                       "a node in [0, " + std::to_string(node_count) + ")", std::to_string(n.node));
    }
    if (layouts != nullptr) (*layouts)[n.node] = layout;
    nodes[n.node] = std::move(n);
  }
  return nodes;
}

}  // namespace rfekit::io
