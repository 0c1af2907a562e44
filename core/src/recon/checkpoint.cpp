#include "cine/recon/checkpoint.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <vector>
#include <string>

#include "cine/atomic_file.h"
#include "cine/log.h"
#include "cine/recon/trainer.h"

namespace cine::recon {
namespace {

constexpr char kMagic[8] = {'C', 'I', 'N', 'E', 'C', 'K', 'P', 'T'};
// Version 2 added the training options (describe_options) after the version.
constexpr uint32_t kVersion = 2;

// The option lines that differ between a checkpoint and this run, as "name: checkpoint X, this run Y".
std::vector<std::string> option_differences(const std::string& saved, const std::string& current) {
  auto parse = [](const std::string& text) {
    std::map<std::string, std::string> m;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      if (const size_t eq = line.find('='); eq != std::string::npos) m[line.substr(0, eq)] = line.substr(eq + 1);
    return m;
  };
  const auto a = parse(saved), b = parse(current);
  std::vector<std::string> out;
  for (const auto& [name, value] : b) {
    const auto it = a.find(name);
    const std::string old = it == a.end() ? "(absent)" : it->second;
    if (old != value) out.push_back(name + ": checkpoint " + old + ", this run " + value);
  }
  // Options only the checkpoint has (flags written only when on, as random_background, exposure).
  for (const auto& [name, value] : a)
    if (!b.count(name)) out.push_back(name + ": checkpoint " + value + ", this run (absent)");
  return out;
}

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void put_array(std::string& out, const std::vector<T>& v) {
  put(out, uint64_t(v.size()));
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

struct Reader {
  const std::string& data;
  const std::filesystem::path& path;
  size_t pos = 0;
  template <class T>
  Status get(T& v, const char* what) {
    if (pos + sizeof v > data.size())
      return fail(path.string(), ": byte ", pos, ": expected ", what, ", found end of file");
    std::memcpy(&v, data.data() + pos, sizeof v);
    pos += sizeof v;
    return ok_status();
  }
  template <class T>
  Status get_array(std::vector<T>& v, uint64_t expected, const char* what) {
    uint64_t n = 0;
    const size_t at = pos;
    if (Status s = get(n, what); !s) return s;
    if (n != expected)
      return fail(path.string(), ": byte ", at, ": expected ", expected, " values of ", what, ", found ", n);
    if (pos + n * sizeof(T) > data.size())
      return fail(path.string(), ": byte ", pos, ": ", what, " truncated (", n, " values expected)");
    v.resize(n);
    std::memcpy(v.data(), data.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
    return ok_status();
  }
};

void put_group(std::string& out, const std::vector<float>& a, const std::vector<float>& b, const std::vector<float>& c,
               const std::vector<float>& d, const std::vector<float>& e) {
  put_array(out, a), put_array(out, b), put_array(out, c), put_array(out, d), put_array(out, e);
}

}  // namespace

Status save_checkpoint(const std::filesystem::path& path, const Trainer& t) {
  std::string out;
  out.append(kMagic, 8);
  put(out, kVersion);
  const std::string options = describe_options(t.config);
  put(out, uint64_t(options.size()));
  out += options;
  put(out, int32_t(t.iteration));
  put(out, uint64_t(t.rng.state()));
  put(out, t.extent);
  put(out, int64_t(t.adam.step));
  put(out, uint64_t(t.order_pos));
  put_array(out, t.order);
  put(out, uint64_t(t.params.size()));
  put(out, int32_t(t.params.sh_degree));
  const SplatScene& p = t.params;
  put_group(out, p.positions, p.log_scales, p.rotations, p.opacity_logits, p.sh);
  for (const SplatGradients* g : {&t.adam.m, &t.adam.v})
    put_group(out, g->positions, g->log_scales, g->rotations, g->opacity_logits, g->sh);
  put_array(out, t.stats.grad_accum), put_array(out, t.stats.denom), put_array(out, t.stats.max_radii);
  if (t.config.exposure)  // last, so that checkpoints without it read as before (the options say which)
    put_array(out, t.exposure.params), put_array(out, t.exposure.m), put_array(out, t.exposure.v), put_array(out, t.exposure.steps);
  return write_file_atomic(path, out);
}

Status load_checkpoint(const std::filesystem::path& path, Trainer& t) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path.string(), ": cannot open checkpoint");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < 12 || std::memcmp(data.data(), kMagic, 8) != 0)
    return fail(path.string(), ": byte 0: expected a cinesplat checkpoint (magic CINECKPT)");
  Reader r{data, path, 8};
  uint32_t version = 0;
  if (Status s = r.get(version, "version"); !s) return s;
  if (version != kVersion) return fail(path.string(), ": byte 8: expected version ", kVersion, ", found ", version);
  uint64_t options_size = 0;
  if (Status s = r.get(options_size, "training options size"); !s) return s;
  if (options_size > data.size() - r.pos)
    return fail(path.string(), ": byte ", r.pos - 8, ": training options size ", options_size, " exceeds the file");
  const std::string saved_options = data.substr(r.pos, options_size);
  r.pos += options_size;
  // A resume must train as the interrupted run would have; only a longer or shorter run is allowed
  // (its schedule then differs from the original's, which the warning says).
  std::vector<std::string> differ = option_differences(saved_options, describe_options(t.config));
  std::string iterations_note;
  std::erase_if(differ, [&](const std::string& d) { return d.rfind("iterations:", 0) == 0 && (iterations_note = d, true); });
  if (!differ.empty()) {
    std::string list;
    for (const auto& d : differ) list += (list.empty() ? "" : "; ") + d;
    return fail(path.string(), ": made with other training options (", list, "); resume with the options it was made with");
  }
  if (!iterations_note.empty())
    log::warning(path.string() + ": " + iterations_note + "; the schedule follows the new count, so the result differs from an uninterrupted run of either length");
  int32_t iteration = 0, degree = 0;
  uint64_t rng_state = 0, order_pos = 0, n = 0;
  int64_t step = 0;
  float extent = 0;
  Trainer s;  // read into a copy; `t` is left as it was on failure
  Status st = r.get(iteration, "iteration");
  if (st) st = r.get(rng_state, "rng state");
  if (st) st = r.get(extent, "extent");
  if (st) st = r.get(step, "adam step");
  if (st) st = r.get(order_pos, "view order position");
  uint64_t order_n = 0;
  if (st) st = r.get(order_n, "view order size");
  if (st && order_n > (data.size() - r.pos) / 4) st = fail(path.string(), ": byte ", r.pos - 8, ": view order size ", order_n, " exceeds the file");
  if (st) r.pos -= 8, st = r.get_array(s.order, order_n, "view order");
  if (st) st = r.get(n, "gaussian count");
  if (st) st = r.get(degree, "sh degree");
  if (st && (degree < 0 || degree > 3)) st = fail(path.string(), ": byte ", r.pos - 4, ": expected sh degree 0..3, found ", degree);
  if (st && n > data.size()) st = fail(path.string(), ": byte ", r.pos - 12, ": gaussian count ", n, " exceeds the file");
  if (!st) return st;
  const uint64_t K = uint64_t((degree + 1) * (degree + 1));
  s.params.sh_degree = degree;
  auto group = [&](std::vector<float>& a, std::vector<float>& b, std::vector<float>& c, std::vector<float>& d,
                   std::vector<float>& e, const char* what) {
    Status g = r.get_array(a, 3 * n, what);
    if (g) g = r.get_array(b, 3 * n, what);
    if (g) g = r.get_array(c, 4 * n, what);
    if (g) g = r.get_array(d, n, what);
    if (g) g = r.get_array(e, 3 * K * n, what);
    return g;
  };
  SplatScene& p = s.params;
  st = group(p.positions, p.log_scales, p.rotations, p.opacity_logits, p.sh, "parameters");
  if (st) st = group(s.adam.m.positions, s.adam.m.log_scales, s.adam.m.rotations, s.adam.m.opacity_logits, s.adam.m.sh, "adam first moments");
  if (st) st = group(s.adam.v.positions, s.adam.v.log_scales, s.adam.v.rotations, s.adam.v.opacity_logits, s.adam.v.sh, "adam second moments");
  if (st) st = r.get_array(s.stats.grad_accum, n, "gradient statistics");
  if (st) st = r.get_array(s.stats.denom, n, "gradient statistics");
  if (st) st = r.get_array(s.stats.max_radii, n, "radius statistics");
  if (st && t.config.exposure) {
    const uint64_t views = t.exposure.views();
    st = r.get_array(s.exposure.params, views * kExposureParams, "exposure transforms");
    if (st) st = r.get_array(s.exposure.m, views * kExposureParams, "exposure adam first moments");
    if (st) st = r.get_array(s.exposure.v, views * kExposureParams, "exposure adam second moments");
    if (st) st = r.get_array(s.exposure.steps, views, "exposure adam steps");
  }
  if (!st) return st;
  if (degree != t.config.sh_degree)
    return fail(path.string(), ": checkpoint has SH degree ", degree, ", this run is configured for ", t.config.sh_degree);
  t.params = std::move(s.params);
  t.adam.m = std::move(s.adam.m);
  t.adam.v = std::move(s.adam.v);
  t.adam.step = step;
  t.stats = std::move(s.stats);
  if (t.config.exposure) t.exposure = std::move(s.exposure);
  t.order = std::move(s.order);
  t.order_pos = order_pos;
  t.iteration = iteration;
  t.rng.set_state(rng_state);
  t.extent = extent;
  return ok_status();
}

}  // namespace cine::recon
