#include "point_result.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace drillsim::host {

namespace {

class Writer {
 public:
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void text(const std::string& s) {
    u64(s.size());
    raw(s.data(), s.size());
  }
  void reals(const std::vector<double>& v) {
    u64(v.size());
    raw(v.data(), v.size() * sizeof(double));
  }
  std::string bytes;

 private:
  void raw(const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); }
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  std::uint64_t u64() {
    std::uint64_t v;
    raw(&v, sizeof v);
    return v;
  }
  double f64() {
    double v;
    raw(&v, sizeof v);
    return v;
  }
  std::string text() {
    const std::size_t n = count(1);
    std::string s(bytes_.substr(at_, n));
    at_ += n;
    return s;
  }
  std::vector<double> reals() {
    std::vector<double> v(count(sizeof(double)));
    raw(v.data(), v.size() * sizeof(double));
    return v;
  }
  /// A length prefix, checked against what is left so a corrupt buffer cannot ask for terabytes.
  std::size_t count(std::size_t element_size) {
    const std::uint64_t n = u64();
    if (element_size > 0 && n > (bytes_.size() - at_) / element_size)
      throw std::runtime_error("point result buffer is corrupt (length beyond its end)");
    return static_cast<std::size_t>(n);
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  void raw(void* p, std::size_t n) {
    if (bytes_.size() - at_ < n) throw std::runtime_error("point result buffer is truncated");
    std::memcpy(p, bytes_.data() + at_, n);
    at_ += n;
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
};

}  // namespace

std::string encode(const PointResult& r) {
  Writer w;
  w.u64(r.scalars.size());
  for (const auto& [name, value] : r.scalars) {
    w.text(name);
    w.f64(value);
  }
  w.u64(r.tables.size());
  for (const auto& t : r.tables) {
    w.text(t.name);
    w.text(t.doc);
    w.u64(t.columns.size());
    for (const auto& c : t.columns) {
      w.text(c.name);
      w.text(c.unit);
      w.reals(c.values);
    }
  }
  w.u64(r.arrays.size());
  for (const auto& a : r.arrays) {
    w.text(a.name);
    w.text(a.unit);
    w.text(a.doc);
    w.u64(a.shape.size());
    for (auto s : a.shape) w.u64(s);
    w.u64(a.dimension_names.size());
    for (const auto& d : a.dimension_names) w.text(d);
    w.reals(a.data);
    w.u64(a.attributes.size());
    for (const auto& [key, value] : a.attributes) {
      w.text(key);
      w.text(value);
    }
  }
  w.u64(r.had_plots ? 1 : 0);
  w.u64(r.warnings.size());
  for (const auto& s : r.warnings) w.text(s);
  w.text(r.error);
  w.u64(static_cast<std::uint64_t>(r.error_exit));
  return std::move(w.bytes);
}

PointResult decode(std::string_view bytes) {
  Reader in(bytes);
  PointResult r;
  // Every element takes at least 8 bytes, which bounds each count by the bytes left.
  for (std::size_t i = 0, n = in.count(8); i < n; ++i) {
    std::string name = in.text();
    r.scalars.emplace_back(std::move(name), in.f64());
  }
  for (std::size_t i = 0, n = in.count(8); i < n; ++i) {
    Table t;
    t.name = in.text();
    t.doc = in.text();
    for (std::size_t c = 0, m = in.count(8); c < m; ++c) {
      Column column;
      column.name = in.text();
      column.unit = in.text();
      column.values = in.reals();
      t.columns.push_back(std::move(column));
    }
    r.tables.push_back(std::move(t));
  }
  for (std::size_t i = 0, n = in.count(8); i < n; ++i) {
    Array a;
    a.name = in.text();
    a.unit = in.text();
    a.doc = in.text();
    for (std::size_t k = 0, m = in.count(8); k < m; ++k) a.shape.push_back(static_cast<std::size_t>(in.u64()));
    for (std::size_t k = 0, m = in.count(8); k < m; ++k) a.dimension_names.push_back(in.text());
    a.data = in.reals();
    for (std::size_t k = 0, m = in.count(16); k < m; ++k) {
      std::string key = in.text();
      a.attributes.emplace_back(std::move(key), in.text());
    }
    r.arrays.push_back(std::move(a));
  }
  r.had_plots = in.u64() != 0;
  for (std::size_t i = 0, n = in.count(8); i < n; ++i) r.warnings.push_back(in.text());
  r.error = in.text();
  r.error_exit = static_cast<int>(in.u64());
  if (!in.done()) throw std::runtime_error("point result buffer has trailing bytes");
  return r;
}

}  // namespace drillsim::host
