// superpixel_kmeans.cpp — Alg. 1 of seed 001: the textbook loop and the bounded one.
#include "superpixel_kmeans.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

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

// The update step of Alg. 1 and the re-seeding of empty clusters, shared by both methods.
// `old_distance(j)` is the squared distance of point j to its assigned mean before this update.
// Returns the largest movement of a mean; `movement[i]` that of mean i.
template <class OldDistance>
float update_means(const std::vector<float>& x, const std::vector<float>& y,
                   const std::vector<float>& z, std::size_t n,
                   const std::vector<std::int32_t>& assigned, std::vector<Eigen::Vector3f>& means,
                   OldDistance&& old_distance, std::vector<float>& movement, int& reseeded) {
  const std::size_t k = means.size();
  // Four banks of sums, point j in bank j % 4, added up at the end: neighbouring points are
  // mostly in the same cluster, and one bank would make every addition wait for the last.
  constexpr std::size_t kBanks = 4;
  std::vector<double> banks(kBanks * 3 * k, 0.0);
  std::vector<std::size_t> count(k, 0);
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t a = static_cast<std::size_t>(assigned[j]);
    double* s = banks.data() + (j % kBanks) * 3 * k + 3 * a;
    s[0] += x[j];
    s[1] += y[j];
    s[2] += z[j];
    ++count[a];
  }
  std::vector<double> sum(3 * k);
  for (std::size_t c = 0; c < 3 * k; ++c)
    sum[c] = (banks[c] + banks[3 * k + c]) + (banks[6 * k + c] + banks[9 * k + c]);
  const std::vector<Eigen::Vector3f> old = means;
  std::vector<std::size_t> taken;
  for (std::size_t i = 0; i < k; ++i) {
    if (count[i] > 0) {
      const double c = static_cast<double>(count[i]);
      means[i] = Eigen::Vector3f(static_cast<float>(sum[3 * i] / c),
                                 static_cast<float>(sum[3 * i + 1] / c),
                                 static_cast<float>(sum[3 * i + 2] / c));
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
    const float moved = update_means(x, y, z, n, assigned, means,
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

// Every point against every mean, 4 points at a time; keeps the nearest (ties: the lower
// index, as the reference's strict <) and the second-nearest distance for the bounds.
void ContinuousKMeans::full_assignment() {
  const std::size_t n = index_.size();
  const std::size_t k = means_.size();
  for (std::size_t j = 0; j < n; j += 4) {
    Float4 px, py, pz;
    std::memcpy(&px, x_.data() + j, sizeof px);
    std::memcpy(&py, y_.data() + j, sizeof py);
    std::memcpy(&pz, z_.data() + j, sizeof pz);
    Float4 best = {kInf, kInf, kInf, kInf};
    Float4 second = best;
    Int4 which = {0, 0, 0, 0};
    for (std::size_t i = 0; i < k; ++i) {
      const Float4 dx = px - means_[i].x();
      const Float4 dy = py - means_[i].y();
      const Float4 dz = pz - means_[i].z();
      const Float4 d = (dx * dx + dy * dy) + dz * dz;
      const Int4 nearer = d < best;
      second = nearer ? best : (d < second ? d : second);
      which = nearer ? Int4{0, 0, 0, 0} + static_cast<std::int32_t>(i) : which;
      best = nearer ? d : best;
    }
    for (std::size_t l = 0; l < 4 && j + l < n; ++l) {
      assigned_[j + l] = which[l];
      upper_[j + l] = std::sqrt(best[l]);
      lower_[j + l] = std::sqrt(second[l]);
    }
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
  const std::size_t padded = (n + 3) / 4 * 4;
  x_.resize(padded, 0.0f);
  y_.resize(padded, 0.0f);
  z_.resize(padded, 0.0f);
  assigned_.resize(n);
  upper_.resize(n);
  lower_.resize(n);
  std::vector<float> movement, half_gap(k);
  std::vector<Eigen::Vector3f> old;
  for (int iteration = 1; iteration <= options_.max_iterations; ++iteration) {
    if (iteration == 1) {
      full_assignment();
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
      for (std::size_t j = 0; j < n; ++j) {
        const std::int32_t a = assigned_[j];
        const float bound = std::max(lower_[j], half_gap[a]);
        if (upper_[j] + kBoundMargin < bound) continue;
        upper_[j] = std::sqrt(squared_distance(x_[j], y_[j], z_[j], means_[a]));
        if (upper_[j] + kBoundMargin < bound) continue;
        // The bounds do not decide: search all means, exactly as the reference does.
        ++rescanned_;
        float best = kInf, second = kInf;
        std::int32_t which = 0;
        for (std::size_t i = 0; i < k; ++i) {
          const float d = squared_distance(x_[j], y_[j], z_[j], means_[i]);
          if (d < best) {
            second = best;
            best = d;
            which = static_cast<std::int32_t>(i);
          } else if (d < second) {
            second = d;
          }
        }
        assigned_[j] = which;
        upper_[j] = std::sqrt(best);
        lower_[j] = std::sqrt(second);
      }
    }
    old = means_;
    const float moved = update_means(
        x_, y_, z_, n, assigned_, means_,
        [&](std::size_t j) {
          return squared_distance(x_[j], y_[j], z_[j], old[static_cast<std::size_t>(assigned_[j])]);
        },
        movement, outcome.reseeded);
    outcome.iterations = iteration;
    outcome.converged = moved <= options_.tolerance;
    if (outcome.converged || iteration == options_.max_iterations) break;
    // The bounds after the means moved: the own mean may be `movement` farther, any other
    // mean the largest movement among the others nearer.
    std::size_t fastest = 0;
    for (std::size_t i = 1; i < k; ++i)
      if (movement[i] > movement[fastest]) fastest = i;
    float runner_up = 0.0f;
    for (std::size_t i = 0; i < k; ++i)
      if (i != fastest) runner_up = std::max(runner_up, movement[i]);
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t a = static_cast<std::size_t>(assigned_[j]);
      upper_[j] += movement[a];
      lower_[j] -= (a == fastest) ? runner_up : movement[fastest];
    }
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
