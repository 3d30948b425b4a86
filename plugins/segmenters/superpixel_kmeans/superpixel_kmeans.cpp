// superpixel_kmeans.cpp — Alg. 1 of seed 001: the textbook loop and the bounded one.
#include "superpixel_kmeans.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "plexus/cpu.hpp"

namespace plexus::segmenters {
namespace {

using Float4 = float __attribute__((vector_size(16)));
using Int4 = std::int32_t __attribute__((vector_size(16)));
constexpr float kInf = std::numeric_limits<float>::infinity();
// Slack on every Hamerly bound, metres: float rounding of a distance of a few metres is below
// a micrometre, so a skip proven with 0.1 mm to spare is the reference's choice too.
constexpr float kBoundMargin = 1e-4f;

// The squared distance both methods use, one expression so that they round alike.
inline float squared_distance(float px, float py, float pz, const Eigen::Vector3f& m) {
  const float dx = px - m.x();
  const float dy = py - m.y();
  const float dz = pz - m.z();
  return (dx * dx + dy * dy) + dz * dz;
}

bool finite(const pcl::PointXYZ& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

void gather(const pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<std::uint32_t>& index,
            std::vector<float>& x, std::vector<float>& y, std::vector<float>& z) {
  index.clear();
  x.clear();
  y.clear();
  z.clear();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const pcl::PointXYZ& p = cloud[i];
    if (!finite(p)) continue;
    index.push_back(static_cast<std::uint32_t>(i));
    x.push_back(p.x);
    y.push_back(p.y);
    z.push_back(p.z);
  }
}

// The early cases both methods share: true when the frame is done without iterating.
bool trivial_frame(const std::vector<std::uint32_t>& index, int k,
                   std::vector<std::int32_t>& cluster_of) {
  if (index.size() > static_cast<std::size_t>(k)) return false;
  for (std::size_t j = 0; j < index.size(); ++j) cluster_of[index[j]] = static_cast<std::int32_t>(j);
  return true;
}

}  // namespace

// The sums (and counts) of each mean's points for the update step of Alg. 1, in double, in
// four banks: point j goes to bank j % 4 and the banks are added up at the end, because
// neighbouring points are mostly in the same cluster and one bank would make every addition
// wait for the last. Both methods add the points in increasing j, so their sums are bitwise the same.
class PointSums {
 public:
  explicit PointSums(std::size_t k) : k_(k), banks_(kBanks * 3 * k), count_(kBanks * k) {}
  void clear() {
    std::fill(banks_.begin(), banks_.end(), 0.0);
    std::fill(count_.begin(), count_.end(), 0);
  }
  void add(std::size_t j, std::size_t a, float x, float y, float z) {
    double* s = banks_.data() + (j % kBanks) * 3 * k_ + 3 * a;
    s[0] += x;
    s[1] += y;
    s[2] += z;
    ++count_[(j % kBanks) * k_ + a];
  }
  std::size_t count(std::size_t i) const {
    return count_[i] + count_[k_ + i] + count_[2 * k_ + i] + count_[3 * k_ + i];
  }
  // Coordinate c (0 x, 1 y, 2 z) of mean i's sum.
  double sum(std::size_t i, std::size_t c) const {
    const std::size_t at = 3 * i + c;
    const std::size_t bank = 3 * k_;
    return (banks_[at] + banks_[bank + at]) + (banks_[2 * bank + at] + banks_[3 * bank + at]);
  }

 private:
  static constexpr std::size_t kBanks = 4;
  std::size_t k_;
  std::vector<double> banks_;
  std::vector<std::size_t> count_;
};

namespace {

// The update step of Alg. 1 from the sums, and the re-seeding of empty clusters, shared by
// both methods. `old_distance(j)` is the squared distance of point j to its assigned mean
// before this update. Returns the largest movement of a mean; `movement[i]` that of mean i.
template <class OldDistance>
float update_means(const std::vector<float>& x, const std::vector<float>& y,
                   const std::vector<float>& z, std::size_t n,
                   const PointSums& sums, std::vector<Eigen::Vector3f>& means,
                   OldDistance&& old_distance, std::vector<float>& movement, int& reseeded) {
  const std::size_t k = means.size();
  const std::vector<Eigen::Vector3f> old = means;
  std::vector<std::size_t> taken;
  for (std::size_t i = 0; i < k; ++i) {
    if (sums.count(i) > 0) {
      const double c = static_cast<double>(sums.count(i));
      means[i] = Eigen::Vector3f(static_cast<float>(sums.sum(i, 0) / c),
                                 static_cast<float>(sums.sum(i, 1) / c),
                                 static_cast<float>(sums.sum(i, 2) / c));
      continue;
    }
    // Empty: the farthest point from its own mean that no other empty cluster took.
    float farthest = 0.0f;
    std::size_t pick = n;
    for (std::size_t j = 0; j < n; ++j) {
      const float d = old_distance(j);
      if (d > farthest && std::find(taken.begin(), taken.end(), j) == taken.end()) {
        farthest = d;
        pick = j;
      }
    }
    if (pick == n) continue;  // every point sits on a mean: fewer distinct points than k
    taken.push_back(pick);
    means[i] = Eigen::Vector3f(x[pick], y[pick], z[pick]);
    ++reseeded;
  }
  movement.resize(k);
  float largest = 0.0f;
  for (std::size_t i = 0; i < k; ++i) {
    movement[i] = std::sqrt(squared_distance(old[i].x(), old[i].y(), old[i].z(), means[i]));
    largest = std::max(largest, movement[i]);
  }
  return largest;
}

// A uniform double in [0, 1) from 53 bits of the generator: the same on every platform.
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<Eigen::Vector3f> kmeans_plus_plus(const pcl::PointCloud<pcl::PointXYZ>& cloud, int k,
                                              std::uint64_t seed) {
  std::vector<std::uint32_t> index;
  std::vector<float> x, y, z;
  gather(cloud, index, x, y, z);
  const std::size_t n = index.size();
  std::vector<Eigen::Vector3f> means;
  if (n == 0 || k <= 0) return means;
  std::mt19937_64 rng(seed);
  const std::size_t first = std::min(n - 1, static_cast<std::size_t>(uniform(rng) * n));
  means.emplace_back(x[first], y[first], z[first]);
  std::vector<float> nearest(n);
  for (std::size_t j = 0; j < n; ++j) nearest[j] = squared_distance(x[j], y[j], z[j], means[0]);
  while (means.size() < static_cast<std::size_t>(k)) {
    double total = 0.0;
    for (float d : nearest) total += d;
    if (!(total > 0.0)) {  // all points on means already: repeat the first one
      means.push_back(means.front());
      continue;
    }
    const double target = uniform(rng) * total;
    double cumulative = 0.0;
    std::size_t pick = n;
    for (std::size_t j = 0; j < n; ++j) {
      if (nearest[j] <= 0.0f) continue;
      cumulative += nearest[j];
      pick = j;
      if (cumulative > target) break;
    }
    means.emplace_back(x[pick], y[pick], z[pick]);
    for (std::size_t j = 0; j < n; ++j)
      nearest[j] = std::min(nearest[j], squared_distance(x[j], y[j], z[j], means.back()));
  }
  return means;
}

// seed 001, Alg. 1, as written.
KMeansOutcome kmeans_reference(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                               const KMeansOptions& options, std::vector<Eigen::Vector3f>& means,
                               std::vector<std::int32_t>& cluster_of) {
  std::vector<std::uint32_t> index;
  std::vector<float> x, y, z;
  gather(cloud, index, x, y, z);
  cluster_of.assign(cloud.size(), -1);
  KMeansOutcome outcome;
  if (trivial_frame(index, options.k, cluster_of)) return outcome;
  if (means.size() != static_cast<std::size_t>(options.k)) {
    means = kmeans_plus_plus(cloud, options.k, options.seed);  // first frame: Remark 4
    outcome.seeded = true;
  }
  const std::size_t n = index.size();
  std::vector<std::int32_t> assigned(n);
  std::vector<float> best(n), movement;
  PointSums sums(means.size());
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    for (std::size_t j = 0; j < n; ++j) {
      float nearest = kInf;
      std::int32_t a = 0;
      for (std::size_t i = 0; i < means.size(); ++i) {
        const float d = squared_distance(x[j], y[j], z[j], means[i]);
        if (d < nearest) {
          nearest = d;
          a = static_cast<std::int32_t>(i);
        }
      }
      assigned[j] = a;
      best[j] = nearest;
    }
    sums.clear();
    for (std::size_t j = 0; j < n; ++j)
      sums.add(j, static_cast<std::size_t>(assigned[j]), x[j], y[j], z[j]);
    const float moved = update_means(x, y, z, n, sums, means,
                                     [&](std::size_t j) { return best[j]; }, movement,
                                     outcome.reseeded);
    outcome.iterations = iteration;
    outcome.converged = moved <= options.tolerance;
    if (outcome.converged) break;
  }
  for (std::size_t j = 0; j < n; ++j) cluster_of[index[j]] = assigned[j];
  return outcome;
}

ContinuousKMeans::ContinuousKMeans(KMeansOptions options) : options_(options) {}

namespace {

// The nearest mean of each of `Lanes` points at a time against every mean (ties: the lower
// index, as the reference's strict <), the squared distances to it and to the second nearest.
// One lane computes exactly the reference's float expression, so the lane width changes the
// speed only.
template <class FloatV, class IntV, int Lanes>
__attribute__((always_inline)) inline void nearest_two_kernel(
    std::size_t n, const float* x, const float* y, const float* z, const float* mx,
    const float* my, const float* mz, std::size_t k, std::int32_t* which_out, float* best_out,
    float* second_out) {
  for (std::size_t j = 0; j < n; j += Lanes) {
    FloatV px, py, pz;
    std::memcpy(&px, x + j, sizeof px);
    std::memcpy(&py, y + j, sizeof py);
    std::memcpy(&pz, z + j, sizeof pz);
    FloatV best = px - px + kInf;
    FloatV second = best;
    IntV which = IntV{} * 0;
    for (std::size_t i = 0; i < k; ++i) {
      const FloatV dx = px - mx[i];
      const FloatV dy = py - my[i];
      const FloatV dz = pz - mz[i];
      const FloatV d = (dx * dx + dy * dy) + dz * dz;
      const IntV nearer = d < best;
      second = nearer ? best : (d < second ? d : second);
      which = nearer ? IntV{} * 0 + static_cast<std::int32_t>(i) : which;
      best = nearer ? d : best;
    }
    std::memcpy(which_out + j, &which, sizeof which);
    std::memcpy(best_out + j, &best, sizeof best);
    std::memcpy(second_out + j, &second, sizeof second);
  }
}

// One point against every mean, `Lanes` means at a time (`k` a whole number of vectors, the
// spare means far away): each lane keeps the first nearest and the second nearest of its means
// by the reference's rule, and the lanes are merged so that `which` is the first nearest over
// all means and `second` the second smallest distance, as the reference's loop finds them.
template <class FloatV, class IntV, int Lanes>
__attribute__((always_inline)) inline void nearest_two_of_one_kernel(
    float x, float y, float z, const float* mx, const float* my, const float* mz, std::size_t k,
    std::int32_t& which_out, float& best_out, float& second_out) {
  const FloatV px = FloatV{} + x, py = FloatV{} + y, pz = FloatV{} + z;
  FloatV best = FloatV{} + kInf;
  FloatV second = best;
  IntV which = IntV{};
  IntV index;
  for (int l = 0; l < Lanes; ++l) index[l] = l;
  for (std::size_t i = 0; i < k; i += Lanes) {
    FloatV qx, qy, qz;
    std::memcpy(&qx, mx + i, sizeof qx);
    std::memcpy(&qy, my + i, sizeof qy);
    std::memcpy(&qz, mz + i, sizeof qz);
    const FloatV dx = px - qx;
    const FloatV dy = py - qy;
    const FloatV dz = pz - qz;
    const FloatV d = (dx * dx + dy * dy) + dz * dz;
    const IntV nearer = d < best;
    second = nearer ? best : (d < second ? d : second);
    which = nearer ? index : which;
    best = nearer ? d : best;
    index += Lanes;
  }
  int win = 0;
  for (int l = 1; l < Lanes; ++l)
    if (best[l] < best[win] || (best[l] == best[win] && which[l] < which[win])) win = l;
  float two = second[win];
  for (int l = 0; l < Lanes; ++l)
    if (l != win) two = std::min(two, best[l]);
  which_out = which[win];
  best_out = best[win];
  second_out = two;
}

void nearest_two_of_one_sse(float x, float y, float z, const float* mx, const float* my,
                            const float* mz, std::size_t k, std::int32_t& which, float& best,
                            float& second) {
  nearest_two_of_one_kernel<Float4, Int4, 4>(x, y, z, mx, my, mz, k, which, best, second);
}

void nearest_two_sse(std::size_t n, const float* x, const float* y, const float* z,
                     const float* mx, const float* my, const float* mz, std::size_t k,
                     std::int32_t* which, float* best, float* second) {
  nearest_two_kernel<Float4, Int4, 4>(n, x, y, z, mx, my, mz, k, which, best, second);
}

#if defined(__x86_64__) || defined(__i386__)
using Float8 = float __attribute__((vector_size(32)));
using Int8 = std::int32_t __attribute__((vector_size(32)));
// AVX2 without FMA (a fused multiply-add would round differently from the reference), chosen
// at run time by plexus::use_avx2().
__attribute__((target("avx2"))) void nearest_two_avx2(
    std::size_t n, const float* x, const float* y, const float* z, const float* mx,
    const float* my, const float* mz, std::size_t k, std::int32_t* which, float* best,
    float* second) {
  nearest_two_kernel<Float8, Int8, 8>(n, x, y, z, mx, my, mz, k, which, best, second);
}
__attribute__((target("avx2"))) void nearest_two_of_one_avx2(
    float x, float y, float z, const float* mx, const float* my, const float* mz, std::size_t k,
    std::int32_t& which, float& best, float& second) {
  nearest_two_of_one_kernel<Float8, Int8, 8>(x, y, z, mx, my, mz, k, which, best, second);
}
#endif

}  // namespace

// The means as SoA, padded to whole vectors of 8 with means so far away that their squared
// distance to any point is +inf and never the nearest or second nearest.
void ContinuousKMeans::copy_means() {
  const std::size_t k = means_.size();
  const std::size_t padded = (k + 7) / 8 * 8;
  mx_.assign(padded, 1e30f);
  my_.assign(padded, 1e30f);
  mz_.assign(padded, 1e30f);
  for (std::size_t i = 0; i < k; ++i) {
    mx_[i] = means_[i].x();
    my_[i] = means_[i].y();
    mz_[i] = means_[i].z();
  }
}

// Every point against every mean, 8 (AVX2) or 4 points at a time; keeps the nearest and the
// second-nearest distance for the bounds, and adds each point to its mean's sums.
void ContinuousKMeans::full_assignment(PointSums& sums) {
  const std::size_t n = index_.size();
  const std::size_t k = means_.size();
  copy_means();
  // upper_ and lower_ hold the squared distances until the square roots below.
#if defined(__x86_64__) || defined(__i386__)
  if (plexus::use_avx2())
    nearest_two_avx2(n, x_.data(), y_.data(), z_.data(), mx_.data(), my_.data(), mz_.data(), k,
                     assigned_.data(), upper_.data(), lower_.data());
  else
#endif
    nearest_two_sse(n, x_.data(), y_.data(), z_.data(), mx_.data(), my_.data(), mz_.data(), k,
                    assigned_.data(), upper_.data(), lower_.data());
  for (std::size_t j = 0; j < n; ++j) {
    upper_[j] = std::sqrt(upper_[j]);
    lower_[j] = std::sqrt(lower_[j]);
    sums.add(j, static_cast<std::size_t>(assigned_[j]), x_[j], y_[j], z_[j]);
  }
}

KMeansOutcome ContinuousKMeans::run(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                    std::vector<std::int32_t>& cluster_of) {
  gather(cloud, index_, x_, y_, z_);
  cluster_of.assign(cloud.size(), -1);
  rescanned_ = 0;
  KMeansOutcome outcome;
  if (trivial_frame(index_, options_.k, cluster_of)) return outcome;
  if (means_.size() != static_cast<std::size_t>(options_.k)) {
    means_ = kmeans_plus_plus(cloud, options_.k, options_.seed);  // first frame: Remark 4
    outcome.seeded = true;
  }
  const std::size_t n = index_.size();
  const std::size_t k = means_.size();
  const std::size_t padded = (n + 7) / 8 * 8;  // whole vectors of 8 lanes
  x_.resize(padded, 0.0f);
  y_.resize(padded, 0.0f);
  z_.resize(padded, 0.0f);
  assigned_.resize(padded);
  upper_.resize(padded);
  lower_.resize(padded);
  const bool avx2 = plexus::use_avx2();
  std::vector<float> movement(k, 0.0f), half_gap(k);
  std::vector<Eigen::Vector3f> old;
  PointSums sums(k);
  // The bounds' loosening by the previous update: the own mean may be `movement` farther, any
  // other mean the largest movement among the others nearer (the first iteration has none).
  std::size_t fastest = 0;
  float runner_up = 0.0f;
  for (int iteration = 1; iteration <= options_.max_iterations; ++iteration) {
    sums.clear();
    if (iteration == 1) {
      full_assignment(sums);
    } else {
      // Hamerly: half the distance from each mean to its nearest other mean.
      for (std::size_t i = 0; i < k; ++i) {
        float nearest = kInf;
        for (std::size_t b = 0; b < k; ++b)
          if (b != i)
            nearest = std::min(nearest, squared_distance(means_[i].x(), means_[i].y(),
                                                         means_[i].z(), means_[b]));
        half_gap[i] = 0.5f * std::sqrt(nearest);
      }
      // One pass per iteration: loosen the point's bounds by the last update, keep its mean
      // when they prove it, else search, and add the point to its mean's sums.
      copy_means();
      const float fastest_movement = movement[fastest];
      for (std::size_t j = 0; j < n; ++j) {
        std::int32_t a = assigned_[j];
        float upper = upper_[j] + movement[static_cast<std::size_t>(a)];
        float lower = lower_[j] - (static_cast<std::size_t>(a) == fastest ? runner_up
                                                                          : fastest_movement);
        const float bound = std::max(lower, half_gap[static_cast<std::size_t>(a)]);
        if (upper + kBoundMargin >= bound) {
          upper = std::sqrt(squared_distance(x_[j], y_[j], z_[j], means_[a]));
          if (upper + kBoundMargin >= bound) {
            // The bounds do not decide: search all means, as the reference does.
            ++rescanned_;
            float best, second;
#if defined(__x86_64__) || defined(__i386__)
            if (avx2)
              nearest_two_of_one_avx2(x_[j], y_[j], z_[j], mx_.data(), my_.data(), mz_.data(),
                                      mx_.size(), a, best, second);
            else
#endif
              nearest_two_of_one_sse(x_[j], y_[j], z_[j], mx_.data(), my_.data(), mz_.data(),
                                     mx_.size(), a, best, second);
            assigned_[j] = a;
            upper = std::sqrt(best);
            lower = std::sqrt(second);
          }
        }
        upper_[j] = upper;
        lower_[j] = lower;
        sums.add(j, static_cast<std::size_t>(a), x_[j], y_[j], z_[j]);
      }
    }
    old = means_;
    const float moved = update_means(
        x_, y_, z_, n, sums, means_,
        [&](std::size_t j) {
          return squared_distance(x_[j], y_[j], z_[j], old[static_cast<std::size_t>(assigned_[j])]);
        },
        movement, outcome.reseeded);
    outcome.iterations = iteration;
    outcome.converged = moved <= options_.tolerance;
    if (outcome.converged || iteration == options_.max_iterations) break;
    fastest = 0;
    for (std::size_t i = 1; i < k; ++i)
      if (movement[i] > movement[fastest]) fastest = i;
    runner_up = 0.0f;
    for (std::size_t i = 0; i < k; ++i)
      if (i != fastest) runner_up = std::max(runner_up, movement[i]);
  }
  for (std::size_t j = 0; j < n; ++j) cluster_of[index_[j]] = assigned_[j];
  return outcome;
}

std::vector<std::vector<int>> clusters_of(const std::vector<std::int32_t>& cluster_of, int k) {
  std::vector<std::vector<int>> lists(static_cast<std::size_t>(std::max(k, 0)));
  for (std::size_t i = 0; i < cluster_of.size(); ++i)
    if (cluster_of[i] >= 0 && cluster_of[i] < k)
      lists[static_cast<std::size_t>(cluster_of[i])].push_back(static_cast<int>(i));
  lists.erase(std::remove_if(lists.begin(), lists.end(), [](const auto& l) { return l.empty(); }),
              lists.end());
  return lists;
}

}  // namespace plexus::segmenters
