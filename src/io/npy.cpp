#include "io/npy.hpp"

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace vb::io {

std::vector<unsigned char> encode_npy(const std::vector<double>& data,
                                      const std::vector<std::size_t>& shape) {
  std::ostringstream h;
  h << "{'descr': '<f8', 'fortran_order': False, 'shape': (";
  for (std::size_t i = 0; i < shape.size(); ++i)
    h << shape[i] << (shape.size() == 1 || i + 1 < shape.size() ? "," : "")
      << (i + 1 < shape.size() ? " " : "");
  h << "), }";
  std::string header = h.str();
  // Pad so that magic (6) + version (2) + length (2) + header is a multiple of 64, ending in '\n'.
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  std::vector<unsigned char> out = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
  const auto len = static_cast<std::uint16_t>(header.size());
  out.push_back(static_cast<unsigned char>(len & 0xff));
  out.push_back(static_cast<unsigned char>(len >> 8));
  out.insert(out.end(), header.begin(), header.end());
  const auto* p = reinterpret_cast<const unsigned char*>(data.data());
  out.insert(out.end(), p, p + data.size() * sizeof(double));
  return out;
}

std::vector<double> decode_npy(const std::vector<unsigned char>& b, std::vector<std::size_t>& shape,
                               const std::string& what) {
  if (b.size() < 10 || b[0] != 0x93 || std::memcmp(b.data() + 1, "NUMPY", 5) != 0)
    throw Error(what + " is not an NPY file");
  if (b[6] != 1) throw Error(what + ": only NPY format 1.x is read");
  const std::size_t hl = b[8] | (b[9] << 8);
  if (b.size() < 10 + hl) throw Error(what + " is truncated");
  const std::string header(b.begin() + 10, b.begin() + 10 + hl);
  if (header.find("'<f8'") == std::string::npos || header.find("'fortran_order': False") == std::string::npos)
    throw Error(what + ": expected little-endian float64 in C order");
  const auto lp = header.find('(', header.find("'shape'")), rp = header.find(')', lp);
  if (lp == std::string::npos || rp == std::string::npos) throw Error(what + ": no shape in the header");
  shape.clear();
  std::size_t n = 1;
  std::stringstream ss(header.substr(lp + 1, rp - lp - 1));
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    if (tok.find_first_not_of(' ') == std::string::npos) continue;
    // Digits only, and a size the file can hold (a product that overflows, or a token std::stoull throws on,
    // is a damaged header, not a crash: issue 27's fuzz target).
    const auto b0 = tok.find_first_not_of(' '), e0 = tok.find_last_not_of(' ');
    const std::string digits = tok.substr(b0, e0 - b0 + 1);
    if (digits.empty() || digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string::npos)
      throw Error(what + ": the shape in the header is not a list of sizes");
    shape.push_back(std::stoull(digits));
    if (shape.back() != 0 && n > (b.size() / sizeof(double)) / shape.back())
      throw Error(what + ": data size does not match its shape");
    n *= shape.back();
  }
  if (b.size() != 10 + hl + n * sizeof(double)) throw Error(what + ": data size does not match its shape");
  std::vector<double> v(n);
  if (n) std::memcpy(v.data(), b.data() + 10 + hl, n * sizeof(double));
  return v;
}

namespace {

// index.json: what produced the fields and what their numbers mean ("about"), then the fields.
void write_index(const std::string& fdir, const nlohmann::json& fields, const nlohmann::json& about) {
  const nlohmann::json doc = {
      {"format", "vibrobed fields"}, {"version", 2}, {"about", about}, {"fields", fields}};
  write_file_atomic(fdir + "/index.json",
                    doc.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

nlohmann::json read_index(const std::string& fdir) {
  const std::string ipath = fdir + "/index.json";
  if (!file_exists(ipath)) throw Error(ipath + " does not exist: run the scene first (vibrobed run)");
  try {
    const auto bytes = read_file(ipath, std::uint64_t{1} << 30, "fields index");
    return nlohmann::json::parse(bytes.begin(), bytes.end());
  } catch (const nlohmann::json::exception& e) {
    throw Error(ipath + " is not valid JSON: " + e.what());
  }
}

}  // namespace

void write_fields(const std::string& dir, const std::vector<Field>& fields, const std::string& about_json) {
  const std::string fdir = dir + "/fields";
  make_dirs(fdir);
  nlohmann::json index = nlohmann::json::array();
  for (const auto& f : fields) {
    if (f.value.size() != f.size()) throw Error("field " + f.name + ": value size does not match its axes");
    write_file_atomic(fdir + "/" + f.name + ".npy", encode_npy(f.value, f.shape()));
    nlohmann::json e = {{"name", f.name},
                        {"label", f.label},
                        {"units", f.units},
                        {"file", f.name + ".npy"},
                        {"shape", f.shape()},
                        {"samples", f.samples},
                        {"n_effective", f.n_effective}};
    if (!f.error.empty()) {
      if (f.error.size() != f.value.size())
        throw Error("field " + f.name + ": error size differs from value size");
      write_file_atomic(fdir + "/" + f.name + ".err.npy", encode_npy(f.error, f.shape()));
      e["error_file"] = f.name + ".err.npy";
    }
    e["axes"] = nlohmann::json::array();
    for (const auto& a : f.axes) {
      nlohmann::json ja = {{"name", a.name}, {"unit", a.unit}, {"coords", a.coords}};
      if (!a.origin.empty()) ja["origin"] = a.origin;
      e["axes"].push_back(ja);
    }
    e["attrs"] = f.attrs;
    index.push_back(e);
  }
  write_index(fdir, index, about_json.empty() ? nlohmann::json::object() : nlohmann::json::parse(about_json));
}

std::vector<std::string> copy_fields(const std::string& from_dir, const std::string& to,
                                     const std::vector<std::string>& names) {
  const std::string fdir = from_dir + "/fields";
  const nlohmann::json doc = read_index(fdir);
  const nlohmann::json& all = doc.is_array() ? doc : doc.at("fields");
  for (const auto& n : names) {
    const bool known =
        std::any_of(all.begin(), all.end(), [&](const nlohmann::json& e) { return e.at("name") == n; });
    if (!known) throw Error("export.fields: '" + n + "' is not among the fields in " + fdir);
  }
  make_dirs(to);
  nlohmann::json kept = nlohmann::json::array();
  std::vector<std::string> copied;
  for (const auto& e : all) {
    const std::string name = e.at("name").get<std::string>();
    if (!names.empty() && std::find(names.begin(), names.end(), name) == names.end()) continue;
    for (const char* k : {"file", "error_file"})
      if (e.contains(k)) {
        const std::string file = e[k].get<std::string>();
        write_file_atomic(to + "/" + file, read_file(fdir + "/" + file));
        copied.push_back(file);
      }
    kept.push_back(e);
  }
  write_index(to, kept,
              doc.is_object() ? doc.value("about", nlohmann::json::object()) : nlohmann::json::object());
  copied.push_back("index.json");
  return copied;
}

std::vector<Field> read_fields(const std::string& dir) {
  const std::string fdir = dir + "/fields";
  const std::string ipath = fdir + "/index.json";
  const nlohmann::json doc = read_index(fdir);
  std::vector<Field> out;
  try {
    // Version 1 was the bare array of fields; version 2 is {"about": …, "fields": […]}.
    const nlohmann::json& index = doc.is_array() ? doc : doc.at("fields");
    for (const auto& e : index) {
      Field f;
      f.name = e.at("name").get<std::string>();
      f.label = e.value("label", f.name);
      f.units = e.value("units", "");
      f.samples = e.value("samples", 0.0);
      f.n_effective = e.value("n_effective", 0.0);
      for (const auto& a : e.at("axes"))
        f.axes.push_back({a.at("name"), a.value("unit", ""), a.at("coords"), a.value("origin", "")});
      if (e.contains("attrs")) f.attrs = e["attrs"].get<std::map<std::string, double>>();
      std::vector<std::size_t> shape;
      const std::string vf = fdir + "/" + e.at("file").get<std::string>();
      f.value = decode_npy(read_file(vf), shape, vf);
      if (shape != f.shape()) throw Error(vf + ": shape differs from index.json");
      if (e.contains("error_file")) {
        const std::string ef = fdir + "/" + e["error_file"].get<std::string>();
        f.error = decode_npy(read_file(ef), shape, ef);
        if (shape != f.shape()) throw Error(ef + ": shape differs from index.json");
      }
      out.push_back(std::move(f));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(ipath + " is inconsistent: " + e.what());
  }
  return out;
}

}  // namespace vb::io
