#include "io/npy.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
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
    const auto a = tok.find_first_not_of(' ');
    if (a == std::string::npos) continue;
    const auto z = tok.find_last_not_of(' ') + 1;
    std::size_t d = 0;
    const auto [end, ec] = std::from_chars(tok.data() + a, tok.data() + z, d);
    if (ec != std::errc() || end != tok.data() + z)
      throw Error(what + ": the header's shape has '" + tok.substr(a, z - a) + "', not a size");
    shape.push_back(d);
    // Bounded by the file's own size as it goes: a shape claiming more elements than the bytes hold (or
    // one whose product overflows) is refused here.
    if (d != 0 && n > (b.size() / sizeof(double)) / d)
      throw Error(what + ": data size does not match its shape");
    n *= d;
  }
  if (b.size() != 10 + hl + n * sizeof(double)) throw Error(what + ": data size does not match its shape");
  std::vector<double> v(n);
  if (n) std::memcpy(v.data(), b.data() + 10 + hl, n * sizeof(double));
  return v;
}

namespace {

void write_staged(const std::string& stage, const std::vector<Field>& fields, const nlohmann::json& about);

std::string index_text(const nlohmann::json& fields, const nlohmann::json& about) {
  const nlohmann::json doc = {
      {"format", "vibrobed fields"}, {"version", 2}, {"about", about}, {"fields", fields}};
  return doc.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

// index.json: what produced the fields and what their numbers mean ("about"), then the fields.
void write_index(const std::string& fdir, const nlohmann::json& fields, const nlohmann::json& about) {
  write_file_atomic(fdir + "/index.json", index_text(fields, about));
}

// A file of a staging folder: written and flushed in place (the folder is what gets renamed).
void write_file_synced(const std::string& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error("cannot write " + path + ": " + std::strerror(errno));
  std::size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + off, bytes.size() - off);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      throw Error("cannot write " + path + ": " + why + " (disk full?); the previous fields are untouched");
    }
    off += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0)
    throw Error("cannot flush " + path + " to disk; the previous fields are untouched");
}
void write_file_synced(const std::string& path, const std::vector<unsigned char>& bytes) {
  write_file_synced(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void sync_folder(const std::string& dir) {
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

// Puts the complete folder `stage` in place of `target` in one step: renameat2(RENAME_EXCHANGE) swaps the two
// names atomically (the old set then sits at `stage` and is removed); without it (a file system or kernel
// that lacks it) the old set is renamed aside first, so a reader in between finds no fields rather than a
// mix.
void swap_in(const std::string& stage, const std::string& target) {
  const std::string parent = std::filesystem::path(target).parent_path().string();
  std::error_code ec;
  auto fail = [&](const std::string& what) {
    const std::string why = std::strerror(errno);
    std::filesystem::remove_all(stage, ec);
    throw Error("cannot " + what + ": " + why + "; the previous " + target + " is untouched");
  };
  struct stat st {};
  if (::lstat(target.c_str(), &st) != 0 && errno == ENOENT) {
    if (::rename(stage.c_str(), target.c_str()) != 0) fail("rename " + stage + " to " + target);
  } else if (::renameat2(AT_FDCWD, stage.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    sync_folder(parent.empty() ? "." : parent);
  } else if (errno == EINVAL || errno == ENOSYS || errno == EOPNOTSUPP) {
    const std::string aside = target + ".old.tmp." + std::to_string(::getpid());
    std::filesystem::remove_all(aside, ec);
    if (::rename(target.c_str(), aside.c_str()) != 0) fail("rename " + target + " aside to " + aside);
    if (::rename(stage.c_str(), target.c_str()) != 0) {
      const int err = errno;
      [[maybe_unused]] const int back = ::rename(aside.c_str(), target.c_str());
      errno = err;
      fail("rename " + stage + " to " + target);
    }
    sync_folder(parent.empty() ? "." : parent);
    std::filesystem::remove_all(aside, ec);
    return;
  } else {
    fail("swap " + stage + " with " + target);
  }
  sync_folder(parent.empty() ? "." : parent);
  std::filesystem::remove_all(stage, ec);
}

nlohmann::json parse_index(const std::vector<unsigned char>& bytes, const std::string& ipath) {
  try {
    return nlohmann::json::parse(bytes.begin(), bytes.end());
  } catch (const nlohmann::json::exception& e) {
    throw Error(ipath + " is not valid JSON: " + e.what());
  }
}

std::vector<unsigned char> read_index_bytes(const std::string& fdir) {
  const std::string ipath = fdir + "/index.json";
  if (!file_exists(ipath)) {
    // Where the swap is two renames, a writer stopped between them leaves the old set aside and none in
    // place.
    std::error_code ec;
    const std::filesystem::path f(fdir);
    for (auto it = std::filesystem::directory_iterator(f.parent_path().empty() ? "." : f.parent_path(), ec);
         !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
      if (it->path().filename().string().rfind(f.filename().string() + ".old.tmp.", 0) == 0) {
        const std::string dir = f.parent_path().string();
        throw Error(fdir + " is missing: a writer was stopped while swapping in new fields (the old set is " +
                    it->path().string() + "); nothing was read: `vibrobed run --resume --out " + dir +
                    "` finishes a run that was stopped, `vibrobed analyze " + dir +
                    "` rewrites both from its saved statistics");
      }
    throw Error(ipath + " does not exist: run the scene first (vibrobed run)");
  }
  return read_file(ipath, std::uint64_t{1} << 30, "fields index");
}

nlohmann::json read_index(const std::string& fdir) {
  return parse_index(read_index_bytes(fdir), fdir + "/index.json");
}

// index.json's "about" names the analysis that wrote the fields ("fields_hash", a hash of their contents,
// and its "cycles"); the "stats" of summary.json beside them names the same one. Fields and summary are two
// renames, so a writer stopped between them leaves a pair that disagrees: refused, naming the repair.
void check_fields_match_summary(const std::string& dir, const nlohmann::json& index_doc) {
  if (!index_doc.is_object() || !index_doc.contains("about") || !index_doc["about"].is_object()) return;
  const nlohmann::json& about = index_doc["about"];
  if (!about.contains("fields_hash")) return;  // written by a version that did not pair them, or no run's
  const std::string id = about["fields_hash"].is_string() ? about["fields_hash"].get<std::string>() : "?";
  auto cycles_of = [](const nlohmann::json& j) {
    return j.is_number() ? std::to_string(j.get<std::int64_t>()) + " cycles" : std::string("? cycles");
  };
  const std::string repair = "; nothing was read: `vibrobed run --resume --out " + dir +
                             "` finishes a run that was stopped, `vibrobed analyze " + dir +
                             "` rewrites both from its saved statistics";
  const std::string spath = dir + "/summary.json";
  if (!file_exists(spath))
    throw Error(dir + "/fields (analysis " + id + ", " + cycles_of(about.value("cycles", nlohmann::json())) +
                ") has no summary.json beside it: the writer was stopped between the two" + repair);
  nlohmann::json summary;
  try {
    const auto bytes = read_file(spath, std::uint64_t{1} << 30, "run summary");
    summary = nlohmann::json::parse(bytes.begin(), bytes.end());
  } catch (const nlohmann::json::exception& e) {
    throw Error(spath + " is not valid JSON (" + e.what() + ")" + repair);
  }
  const nlohmann::json stats =
      summary.is_object() && summary.contains("stats") ? summary["stats"] : nlohmann::json::object();
  if (!stats.is_object() || !stats.contains("fields_hash"))
    throw Error(spath + " does not describe the fields in " + dir + "/fields (analysis " + id + ", " +
                cycles_of(about.value("cycles", nlohmann::json())) +
                "): it was written by a run in progress or stopped before its analysis" + repair);
  if (stats["fields_hash"] != about["fields_hash"]) {
    const nlohmann::json sc = stats.contains("scalars") && stats["scalars"].contains("cycles")
                                  ? stats["scalars"]["cycles"].value("value", nlohmann::json())
                                  : nlohmann::json();
    throw Error(dir + "/fields (analysis " + id + ", " + cycles_of(about.value("cycles", nlohmann::json())) +
                ") and " + spath + " (analysis " + stats["fields_hash"].dump() + ", " + cycles_of(sc) +
                ") are from different analyses: a writer was stopped between the two" + repair);
  }
}

}  // namespace

void write_fields(const std::string& dir, const std::vector<Field>& fields, const std::string& about_json) {
  const nlohmann::json about =
      about_json.empty() ? nlohmann::json::object() : nlohmann::json::parse(about_json);
  for (const auto& f : fields) {
    if (f.value.size() != f.size()) throw Error("field " + f.name + ": value size does not match its axes");
    if (f.jack.size() != f.replicas() * f.size())
      throw Error("field " + f.name + ": jackknife replicas do not match their groups");
    if (!f.error.empty() && f.error.size() != f.value.size())
      throw Error("field " + f.name + ": error size differs from value size");
  }
  // The whole set goes into a staging folder first and is swapped in with one rename: a writer stopped at
  // any point leaves the previous set or the new one, never a mix (a stopped writer's staging folder is a
  // temporary, NAME.tmp.PID, that remove_stale_temporaries takes away).
  const std::string fdir = dir + "/fields";
  const std::string stage = fdir + ".tmp." + std::to_string(::getpid());
  std::error_code ec;
  std::filesystem::remove_all(stage, ec);
  make_dirs(stage);
  try {
    write_staged(stage, fields, about);
  } catch (...) {
    std::filesystem::remove_all(stage, ec);
    throw;
  }
  swap_in(stage, fdir);
}

namespace {

void write_staged(const std::string& stage, const std::vector<Field>& fields, const nlohmann::json& about) {
  nlohmann::json index = nlohmann::json::array();
  for (const auto& f : fields) {
    write_file_synced(stage + "/" + f.name + ".npy", encode_npy(f.value, f.shape()));
    nlohmann::json e = {{"name", f.name},
                        {"label", f.label},
                        {"units", f.units},
                        {"file", f.name + ".npy"},
                        {"shape", f.shape()},
                        {"samples", f.samples},
                        {"n_effective", f.n_effective}};
    if (!f.error.empty()) {
      write_file_synced(stage + "/" + f.name + ".err.npy", encode_npy(f.error, f.shape()));
      e["error_file"] = f.name + ".err.npy";
    }
    if (!f.jack.empty()) {
      std::vector<std::size_t> shape{f.replicas()};
      for (std::size_t n : f.shape()) shape.push_back(n);
      write_file_synced(stage + "/" + f.name + ".jack.npy", encode_npy(f.jack, shape));
      e["jackknife"] = {{"file", f.name + ".jack.npy"}, {"groups", f.jack_groups}};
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
  write_file_synced(stage + "/index.json", index_text(index, about));
  sync_folder(stage);
}

}  // namespace

std::vector<std::string> copy_fields(const std::string& from_dir, const std::string& to,
                                     const std::vector<std::string>& names) {
  const std::string fdir = from_dir + "/fields";
  const nlohmann::json doc = read_index(fdir);
  check_fields_match_summary(from_dir, doc);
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
    std::vector<std::string> files;
    for (const char* k : {"file", "error_file"})
      if (e.contains(k)) files.push_back(e[k].get<std::string>());
    if (e.contains("jackknife")) files.push_back(e["jackknife"].at("file").get<std::string>());
    for (const std::string& file : files) {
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

namespace {

// NAME.jack.npy: [J, *shape] with J the sum of the groups (Field::jack).
void read_replicas(const nlohmann::json& jk, const std::string& fdir, Field& f) {
  const std::string jf = fdir + "/" + jk.at("file").get<std::string>();
  f.jack_groups = jk.at("groups").get<std::vector<int>>();
  for (int g : f.jack_groups)
    if (g < 2) throw Error(jf + ": index.json gives a replica group of fewer than two blocks");
  std::vector<std::size_t> shape;
  f.jack = decode_npy(read_file(jf), shape, jf);
  std::vector<std::size_t> want{f.replicas()};
  for (std::size_t n : f.shape()) want.push_back(n);
  if (shape != want)
    throw Error(jf + ": shape differs from index.json's (replicas of its groups × the field's shape)");
}

std::vector<Field> read_fields_of(const nlohmann::json& doc, const std::string& fdir,
                                  const std::string& ipath) {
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
      if (e.contains("jackknife")) read_replicas(e["jackknife"], fdir, f);
      out.push_back(std::move(f));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(ipath + " is inconsistent: " + e.what());
  }
  return out;
}

}  // namespace

std::vector<Field> read_fields(const std::string& dir) {
  const std::string fdir = dir + "/fields";
  const std::string ipath = fdir + "/index.json";
  // A writer swaps the whole folder in at once; a reader that straddled a swap (index.json before and after
  // differ) reads again rather than keep arrays of two sets.
  for (int attempt = 0;; ++attempt) {
    const std::vector<unsigned char> before = read_index_bytes(fdir);
    const nlohmann::json doc = parse_index(before, ipath);
    std::vector<Field> out;
    try {
      out = read_fields_of(doc, fdir, ipath);
    } catch (const Error&) {
      if (attempt < 3 && read_index_bytes(fdir) != before) continue;
      throw;
    }
    if (read_index_bytes(fdir) != before) {
      if (attempt < 3) continue;
      throw Error(fdir +
                  " kept changing while being read (a run or vibrobed analyze is writing it): read it "
                  "again when that is done");
    }
    check_fields_match_summary(dir, doc);
    return out;
  }
}

std::vector<std::string> indexed_field_names(const std::string& dir) {
  std::vector<std::string> names;
  try {
    const nlohmann::json doc = read_index(dir + "/fields");
    for (const auto& e : doc.is_array() ? doc : doc.at("fields"))
      names.push_back(e.at("name").get<std::string>());
  } catch (const std::exception&) {
    return {};
  }
  return names;
}

}  // namespace vb::io
