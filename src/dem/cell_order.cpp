#include "dem/cell_order.hpp"

#include <initializer_list>
#include <utility>

namespace vb::dem {

void CellOrder::start(Index n) {
  id_.clear();
  export_step_ = -1;
  if (n < kSortedFrom) return;
  id_.resize(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) id_[i] = i;
}

void CellOrder::sort(Particles& p, std::span<std::vector<double>> extra, const std::vector<Index>& small,
                     double width, double cell) {
  cells_.bin(p.x.data(), p.z.data(), small, width, cell);
  const std::vector<Index>& order = cells_.items();
  const Index n = p.size();
  src_.resize(static_cast<std::size_t>(n));
  for (Index k = 0; k < n; ++k) src_[k] = k;
  for (std::size_t u = 0; u < small.size(); ++u) src_[small[u]] = order[u];
  tmp_.resize(static_cast<std::size_t>(n));
  auto gather = [&](std::vector<double>& v) {
    if (v.size() != static_cast<std::size_t>(n)) return;
    for (Index k = 0; k < n; ++k) tmp_[k] = v[src_[k]];
    v.swap(tmp_);
  };
  for (auto* v : {&p.x, &p.z, &p.vx, &p.vz, &p.ax, &p.az, &p.radius, &p.inv_mass, &p.mass, &p.omega, &p.alpha,
                  &p.theta, &p.inv_inertia, &p.xi_floor})
    gather(*v);
  for (auto& v : extra) gather(v);
  std::vector<std::uint8_t> species(p.species.size());
  for (Index k = 0; k < n; ++k) species[k] = p.species[src_[k]];
  p.species.swap(species);
  std::vector<Index> ids(id_.size());
  for (Index k = 0; k < n; ++k) ids[k] = id_[src_[k]];
  id_.swap(ids);
}

const Particles& CellOrder::given(const Particles& p, std::int64_t step) const {
  if (export_step_ == step) return export_;
  const auto n = static_cast<std::size_t>(p.size());
  for (auto* v : {&export_.x, &export_.z, &export_.vx, &export_.vz, &export_.radius, &export_.mass})
    v->resize(n);
  export_.species.resize(n);
  for (auto* v : {&export_.omega, &export_.theta}) v->resize(p.rotates() ? n : 0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(id_[k]);
    export_.x[i] = p.x[k];
    export_.z[i] = p.z[k];
    export_.vx[i] = p.vx[k];
    export_.vz[i] = p.vz[k];
    export_.radius[i] = p.radius[k];
    export_.mass[i] = p.mass[k];
    export_.species[i] = p.species[k];
    if (p.rotates()) {
      export_.omega[i] = p.omega[k];
      export_.theta[i] = p.theta[k];
    }
  }
  export_step_ = step;
  return export_;
}

std::vector<Index> CellOrder::read(ByteReader& r, std::uint32_t version,
                                   const std::vector<Index>& large) const {
  const auto n = static_cast<Index>(id_.size());
  std::vector<Index> ids;
  if (version == 3) {
    ids = r.get_vec<Index>();
    if (id_.empty() || ids.size() != id_.size()) r.fail("the particles do not match this scene (count)");
    std::vector<std::uint8_t> seen(ids.size(), 0);
    for (Index k = 0; k < n; ++k) {
      if (ids[k] < 0 || ids[k] >= n || seen[ids[k]]) r.fail("the storage order is not a permutation");
      seen[ids[k]] = 1;
    }
    for (const Index b : large)
      if (ids[b] != b) r.fail("the storage order moves a large particle");
  } else if (!id_.empty()) {
    ids.resize(id_.size());
    for (Index k = 0; k < n; ++k) ids[k] = k;  // an unsorted state: storage in the given order
  }
  return ids;
}

void CellOrder::adopt(std::vector<Index> ids) {
  id_ = std::move(ids);
  export_step_ = -1;
}

std::size_t CellOrder::bytes() const {
  std::size_t b = (id_.capacity() + src_.capacity()) * sizeof(Index) + tmp_.capacity() * sizeof(double) +
                  cells_.bytes() + export_.species.capacity();
  for (const auto* v : {&export_.x, &export_.z, &export_.vx, &export_.vz, &export_.radius, &export_.mass})
    b += v->capacity() * sizeof(double);
  return b;
}

}  // namespace vb::dem
