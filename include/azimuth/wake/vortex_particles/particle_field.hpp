// Vortex particle field: SIMD-aligned structure-of-arrays storage with stable removal/compaction.
#pragma once

#include <xsimd/xsimd.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "azimuth/core/error.hpp"
#include "azimuth/core/types.hpp"
#include "azimuth/wake/vortex_particles/views.hpp"

namespace azimuth::vpm {

/// Byte alignment of every particle array: 64 bytes, the width of the widest batch
/// (AVX-512) and a cache line, so any xsimd batch may use aligned loads from index 0.
inline constexpr std::size_t field_alignment = 64;

/// A vector whose data() is aligned to field_alignment bytes.
template <class T>
using aligned_vector = std::vector<T, xsimd::aligned_allocator<T, field_alignment>>;

/// A set of vortex particles stored as a structure of arrays of scalar S (float or double).
///
/// Each particle has a position x [m], a vector strength alpha = vorticity x volume [m^4/s]
/// (equivalently circulation x length), a core size sigma [m], a unique id (monotonic in the
/// order of creation, never reused) and an age [s] since creation. Vectors are in whatever
/// inertial frame the caller uses (the rotor solver uses the hub frame H); the field itself
/// is frame-agnostic.
///
/// Removal is two-phase: remove(i) / remove_if(pred) only mark particles; the marked particles
/// stay in the arrays (and in view()) until compact() drops them, keeping the relative order of
/// the survivors (stable), so indices are stable between two compactions and results do not
/// depend on the removal pattern. Every structural change (add, compact, clear) bumps
/// revision(), which lets multistep integrators detect that their history is stale.
template <class S = double>
class particle_field {
  static_assert(std::is_floating_point_v<S>, "particle_field scalar must be float or double");

 public:
  using scalar = S;  ///< storage scalar

  particle_field() = default;

  /// Number of stored particles (including those marked for removal but not yet compacted).
  std::size_t size() const noexcept { return x_.size(); }
  /// True when no particle is stored.
  bool empty() const noexcept { return x_.empty(); }
  /// Reserves room for n particles in every array.
  void reserve(std::size_t n) {
    for (auto* a : arrays()) a->reserve(n);
    id_.reserve(n);
    age_.reserve(n);
    marked_.reserve(n);
  }
  /// Removes every particle (ids keep increasing; they are never reused).
  void clear() noexcept {
    for (auto* a : arrays()) a->clear();
    id_.clear();
    age_.clear();
    marked_.clear();
    n_marked_ = 0;
    ++revision_;
  }

  /// Appends a particle at position pos [m] with strength alpha [m^4/s] and core size sigma [m]
  /// (sigma > 0). Age starts at age0 [s]. Returns the new particle's index (== old size()).
  /// Throws parameter_error for a non-finite position or strength or a non-positive core.
  std::size_t add(const vec3& pos, const vec3& alpha, double sigma, double age0 = 0) {
    for (int k = 0; k < 3; ++k) {
      require_finite(pos[k], "particle_field.add.pos");
      require_finite(alpha[k], "particle_field.add.alpha");
    }
    require_positive(sigma, "particle_field.add.sigma");
    require_non_negative(age0, "particle_field.add.age0");
    x_.push_back(static_cast<S>(pos[0]));
    y_.push_back(static_cast<S>(pos[1]));
    z_.push_back(static_cast<S>(pos[2]));
    ax_.push_back(static_cast<S>(alpha[0]));
    ay_.push_back(static_cast<S>(alpha[1]));
    az_.push_back(static_cast<S>(alpha[2]));
    sigma_.push_back(static_cast<S>(sigma));
    id_.push_back(next_id_++);
    age_.push_back(age0);
    marked_.push_back(0);
    ++revision_;
    return x_.size() - 1;
  }

  /// Marks particle i for removal at the next compact(). Marking twice is harmless.
  /// Throws parameter_error when i >= size().
  void remove(std::size_t i) {
    check_index(i);
    if (!marked_[i]) {
      marked_[i] = 1;
      ++n_marked_;
    }
  }

  /// Marks every particle i for which pred(i) is true (pred receives the index, and may read
  /// the field through the accessors). Returns how many particles were newly marked.
  template <class Pred>
  std::size_t remove_if(Pred&& pred) {
    std::size_t count = 0;
    for (std::size_t i = 0; i < size(); ++i) {
      if (!marked_[i] && pred(i)) {
        marked_[i] = 1;
        ++n_marked_;
        ++count;
      }
    }
    return count;
  }

  /// True when particle i is marked for removal.
  bool marked(std::size_t i) const {
    check_index(i);
    return marked_[i] != 0;
  }
  /// Number of particles marked for removal and not yet compacted.
  std::size_t marked_count() const noexcept { return n_marked_; }

  /// Drops the marked particles, keeping the survivors in their previous relative order.
  /// O(size()), no reallocation. Returns the number of particles removed.
  std::size_t compact() {
    if (n_marked_ == 0) return 0;
    std::size_t w = 0;
    const std::size_t n = size();
    for (std::size_t r = 0; r < n; ++r) {
      if (marked_[r]) continue;
      if (w != r) {
        for (auto* a : arrays()) (*a)[w] = (*a)[r];
        id_[w] = id_[r];
        age_[w] = age_[r];
      }
      marked_[w] = 0;
      ++w;
    }
    for (auto* a : arrays()) a->resize(w);
    id_.resize(w);
    age_.resize(w);
    marked_.resize(w);
    const std::size_t removed = n_marked_;
    n_marked_ = 0;
    ++revision_;
    return removed;
  }

  /// Counter bumped by every structural change (add, compact, clear).
  std::uint64_t revision() const noexcept { return revision_; }

  // --- element accessors (double in, double out; stored as S) ---------------------------------

  /// Position of particle i [m].
  vec3 position(std::size_t i) const { return {double(x_[i]), double(y_[i]), double(z_[i])}; }
  /// Vector strength of particle i [m^4/s].
  vec3 alpha(std::size_t i) const { return {double(ax_[i]), double(ay_[i]), double(az_[i])}; }
  /// Core size of particle i [m].
  double sigma(std::size_t i) const { return double(sigma_[i]); }
  /// Unique id of particle i (creation order).
  std::uint64_t id(std::size_t i) const { return id_[i]; }
  /// Age of particle i [s].
  double age(std::size_t i) const { return age_[i]; }

  /// Sets the position of particle i [m] (finite).
  void set_position(std::size_t i, const vec3& p) {
    check_index(i);
    for (int k = 0; k < 3; ++k) require_finite(p[k], "particle_field.set_position.p");
    x_[i] = S(p[0]);
    y_[i] = S(p[1]);
    z_[i] = S(p[2]);
  }
  /// Sets the strength of particle i [m^4/s] (finite).
  void set_alpha(std::size_t i, const vec3& a) {
    check_index(i);
    for (int k = 0; k < 3; ++k) require_finite(a[k], "particle_field.set_alpha.a");
    ax_[i] = S(a[0]);
    ay_[i] = S(a[1]);
    az_[i] = S(a[2]);
  }
  /// Sets the core size of particle i [m] (> 0).
  void set_sigma(std::size_t i, double s) {
    check_index(i);
    require_positive(s, "particle_field.set_sigma.s");
    sigma_[i] = S(s);
  }
  /// Adds dt [s] to the age of every particle.
  void age_by(double dt) {
    for (auto& a : age_) a += dt;
  }

  // --- raw arrays (64-byte aligned, length size()) ---------------------------------------------
  // Mutable access is unchecked: the dynamics write through these; diagnostics catch NaN/Inf.

  S* x() noexcept { return x_.data(); }                             ///< x coordinates [m]
  S* y() noexcept { return y_.data(); }                             ///< y coordinates [m]
  S* z() noexcept { return z_.data(); }                             ///< z coordinates [m]
  S* ax() noexcept { return ax_.data(); }                           ///< alpha_x [m^4/s]
  S* ay() noexcept { return ay_.data(); }                           ///< alpha_y [m^4/s]
  S* az() noexcept { return az_.data(); }                           ///< alpha_z [m^4/s]
  S* sigma() noexcept { return sigma_.data(); }                     ///< core sizes [m]
  const S* x() const noexcept { return x_.data(); }                 ///< x coordinates [m]
  const S* y() const noexcept { return y_.data(); }                 ///< y coordinates [m]
  const S* z() const noexcept { return z_.data(); }                 ///< z coordinates [m]
  const S* ax() const noexcept { return ax_.data(); }               ///< alpha_x [m^4/s]
  const S* ay() const noexcept { return ay_.data(); }               ///< alpha_y [m^4/s]
  const S* az() const noexcept { return az_.data(); }               ///< alpha_z [m^4/s]
  const S* sigma() const noexcept { return sigma_.data(); }         ///< core sizes [m]
  const std::uint64_t* ids() const noexcept { return id_.data(); }  ///< ids
  const double* ages() const noexcept { return age_.data(); }       ///< ages [s]

  /// The particles as induction sources (valid until the next add/compact/clear).
  source_view<S> view() const noexcept {
    return {x_.data(),  y_.data(),  z_.data(),     ax_.data(),
            ay_.data(), az_.data(), sigma_.data(), size()};
  }
  /// The particle positions (with their cores) as induction targets.
  target_view<S> targets() const noexcept {
    return {x_.data(), y_.data(), z_.data(), sigma_.data(), size()};
  }

  /// Saves or restores the field (core/archive.hpp): every particle's position, strength, core,
  /// id and age, the next id and the revision, so that a restored field continues exactly (ids
  /// and the integrator's AB2 history by id). Pending removals are compacted first on save.
  template <class Ar>
  friend void serialize(Ar& ar, particle_field& f) {
    f.compact();
    ar("x", f.x_);
    ar("y", f.y_);
    ar("z", f.z_);
    ar("ax", f.ax_);
    ar("ay", f.ay_);
    ar("az", f.az_);
    ar("sigma", f.sigma_);
    ar("id", f.id_);
    ar("age", f.age_);
    ar("next_id", f.next_id_);
    ar("revision", f.revision_);
    const std::size_t n = f.x_.size();
    for (auto* a : f.arrays())
      if (a->size() != n)
        throw parameter_error("particle_field", "restored arrays of different lengths");
    if (f.id_.size() != n || f.age_.size() != n)
      throw parameter_error("particle_field", "restored ids or ages of a different length");
    f.marked_.assign(n, 0);
    f.n_marked_ = 0;
  }

 private:
  void check_index(std::size_t i) const {
    if (i >= size())
      throw parameter_error("particle_field.i", std::to_string(i) + " out of range (size " +
                                                    std::to_string(size()) + ")");
  }
  std::array<aligned_vector<S>*, 7> arrays() noexcept {
    return {&x_, &y_, &z_, &ax_, &ay_, &az_, &sigma_};
  }

  aligned_vector<S> x_, y_, z_, ax_, ay_, az_, sigma_;
  std::vector<std::uint64_t> id_;
  std::vector<double> age_;
  std::vector<unsigned char> marked_;
  std::size_t n_marked_ = 0;
  std::uint64_t next_id_ = 0;
  std::uint64_t revision_ = 0;
};

}  // namespace azimuth::vpm
