// ransac_euclidean_stage.cpp — the ransac_euclidean segmenter stage (seed 000, IV-B: RANSAC plane
// removal, then Euclidean clusters) and the plugin's manifest.
#include <chrono>
#include <numeric>
#include <sstream>

#include "euclidean_clustering.hpp"
#include "plane_removal.hpp"
#include "plexus/plexus.hpp"
#include "plexus/types/cloud.hpp"
#include "plexus/types/clusters.hpp"

namespace {

using plexus::segmenters::ClusterOptions;
using plexus::segmenters::PlaneRemovalOptions;

constexpr double kDefaultEpsAngle = 0.15;  // rad, about 8.6 deg, when `axis` comes alone

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

class RansacEuclidean final : public plexus::Stage {
 public:
  static plexus::StageContract contract() {
    using plexus::ParamSpec;
    const PlaneRemovalOptions planes;
    const ClusterOptions clusters;
    return plexus::ContractBuilder("ransac_euclidean", plexus::StageKind::segmenter)
        .doc("Removes supporting planes by RANSAC, then splits the remaining points into "
             "Euclidean clusters (seed 000, IV-B). Planes are removed while the best one holds "
             "at least min_plane_fraction of the cloud's finite points, up to max_planes; with "
             "`axis`, only planes whose normal lies within eps_angle of it (PCL's "
             "SACMODEL_PERPENDICULAR_PLANE). Clusters join points closer than `tolerance` and "
             "are kept when they have min_points..max_points points. method fast (default): "
             "RANSAC scored on a subsample and refit by least squares, and an exact grid "
             "clustering giving the same clusters as pcl::EuclideanClusterExtraction; method "
             "pcl: pcl::SACSegmentation + pcl::EuclideanClusterExtraction. NaN points are "
             "skipped; a cloud without finite points gives no clusters (counted in "
             "frames_without_points). Plane normals point towards the sensor origin.")
        .input<plexus::Cloud>("cloud", "points in any frame, organized or not")
        .output<plexus::Clusters>("clusters",
                                  "index lists into the input cloud (shared, not copied), each "
                                  "ascending, largest cluster first; removed planes' (a, b, c, "
                                  "d) with unit normal, in the cloud's frame")
        .param(ParamSpec::choice("method", "fast", {"fast", "pcl"})
                   .doc("fast: subsampled RANSAC + exact grid clustering; pcl: PCL's "
                        "SACSegmentation + EuclideanClusterExtraction (kd-tree)"))
        .param(ParamSpec::real("distance_threshold", planes.distance_threshold)
                   .unit("m")
                   .range(1e-4, 10.0)
                   .doc("plane inlier distance"))
        .param(ParamSpec::integer("max_iterations", planes.max_iterations)
                   .range(1, 1000000)
                   .doc("RANSAC hypotheses per plane, at most (both stop earlier at 99 % "
                        "confidence)"))
        .param(ParamSpec::real("min_plane_fraction", planes.min_plane_fraction)
                   .range(0.0, 1.0)
                   .doc("a plane is removed only when it holds at least this fraction of all "
                        "the cloud's finite points"))
        .param(ParamSpec::integer("max_planes", planes.max_planes)
                   .range(0, 1000)
                   .doc("planes removed per frame, at most"))
        .param(ParamSpec::numbers("axis")
                   .size(3)
                   .doc("when given, only planes perpendicular to this axis (normal within "
                        "eps_angle of it) are removed, e.g. [0, 0, 1] for floors in the world "
                        "frame"))
        .param(ParamSpec::real("eps_angle")
                   .unit("rad")
                   .range(1e-6, 1.5708)
                   .doc("with axis: largest angle between a plane's normal and the axis; 0.15 "
                        "when axis is given alone; an error without axis"))
        .param(ParamSpec::integer("seed", 0)
                   .at_least(0)
                   .doc("method fast: RANSAC seed, the same seed gives the same planes (PCL "
                        "seeds itself)"))
        .param(ParamSpec::integer("score_samples", static_cast<std::int64_t>(planes.score_samples))
                   .range(3, 100000000)
                   .doc("method fast: remaining points hypotheses are scored on"))
        .param(ParamSpec::real("tolerance", clusters.tolerance)
                   .unit("m")
                   .range(1e-4, 10.0)
                   .doc("points closer than this join one cluster"))
        .param(ParamSpec::integer("min_points", static_cast<std::int64_t>(clusters.min_points))
                   .at_least(1)
                   .doc("smaller clusters are dropped"))
        .param(ParamSpec::integer("max_points", static_cast<std::int64_t>(clusters.max_points))
                   .at_least(1)
                   .doc("larger clusters are dropped"))
        .build();
  }

  void configure(const plexus::Params& p) override {
    use_pcl_ = p.string("method") == "pcl";
    planes_.distance_threshold = p.real("distance_threshold");
    planes_.max_iterations = static_cast<int>(p.integer("max_iterations"));
    planes_.min_plane_fraction = p.real("min_plane_fraction");
    planes_.max_planes = static_cast<int>(p.integer("max_planes"));
    planes_.seed = static_cast<std::uint64_t>(p.integer("seed"));
    planes_.score_samples = static_cast<std::size_t>(p.integer("score_samples"));
    if (p.has("axis")) {
      const std::vector<double>& a = p.numbers("axis");
      const Eigen::Vector3d axis(a[0], a[1], a[2]);
      if (!axis.allFinite() || !(axis.norm() > 1e-9))
        throw plexus::ParamError("axis", "axis must be a non-zero vector");
      planes_.axis = axis.normalized();
      planes_.eps_angle = p.has("eps_angle") ? p.real("eps_angle") : kDefaultEpsAngle;
    } else if (p.has("eps_angle")) {
      throw plexus::ParamError("eps_angle",
                               "eps_angle needs axis: give the axis the planes' normals must "
                               "lie near, e.g. axis: [0, 0, 1]");
    }
    clusters_.tolerance = p.real("tolerance");
    clusters_.min_points = static_cast<std::size_t>(p.integer("min_points"));
    clusters_.max_points = static_cast<std::size_t>(p.integer("max_points"));
    if (clusters_.max_points < clusters_.min_points) {
      std::ostringstream m;
      m << "max_points (" << clusters_.max_points << ") is below min_points ("
        << clusters_.min_points << "): every cluster would be dropped";
      throw plexus::ParamError("max_points", m.str());
    }
  }

  void process(plexus::StageContext& ctx) override {
    const auto cloud = ctx.input<plexus::Cloud>("cloud");
    // PCL wants a shared pointer to the points: alias the input's, no copy.
    const pcl::PointCloud<pcl::PointXYZ>::ConstPtr points(cloud, &cloud->points);

    const auto plane_start = std::chrono::steady_clock::now();
    if (use_pcl_)
      planes_found_ = plexus::segmenters::remove_planes_pcl(points, planes_);
    else
      plexus::segmenters::remove_planes(cloud->points, planes_, plane_workspace_, planes_found_);
    const double plane_ms = milliseconds_since(plane_start);
    const std::vector<int>& remaining = planes_found_.remaining;
    const std::size_t plane_points = std::accumulate(
        planes_found_.plane_points.begin(), planes_found_.plane_points.end(), std::size_t{0});
    const bool no_points = remaining.empty() && plane_points == 0;

    const auto cluster_start = std::chrono::steady_clock::now();
    plexus::Clusters out;
    out.indices = use_pcl_ ? plexus::segmenters::euclidean_clusters_pcl(points, remaining,
                                                                        clusters_)
                           : plexus::segmenters::euclidean_clusters(cloud->points, remaining,
                                                                    clusters_, &cluster_workspace_);
    const double cluster_ms = milliseconds_since(cluster_start);

    out.cloud = cloud;
    out.planes = planes_found_.planes;
    out.frame_id = cloud->frame_id;
    out.stamp = cloud->stamp;

    plexus::Results& r = ctx.results();
    if (no_points) r.count("frames_without_points");
    r.record("clusters", static_cast<double>(out.indices.size()));
    r.record("planes", static_cast<double>(out.planes.size()));
    r.record("plane_points", static_cast<double>(plane_points));
    r.record("plane_ms", plane_ms);
    r.record("cluster_ms", cluster_ms);
    ctx.output("clusters", std::move(out));
  }

 private:
  bool use_pcl_ = false;
  PlaneRemovalOptions planes_;
  ClusterOptions clusters_;
  // process() never runs concurrently with itself, so one of each suffices; they keep their
  // storage from frame to frame.
  plexus::segmenters::PlaneRemovalWorkspace plane_workspace_;
  plexus::segmenters::PlaneRemovalResult planes_found_;
  plexus::segmenters::ClusteringWorkspace cluster_workspace_;
};

}  // namespace

namespace plexus_ransac_euclidean {
plexus::PluginManifest manifest() {
  plexus::PluginManifest m("ransac_euclidean", "0.1.0");
  m.stage<RansacEuclidean>();
  return m;
}
}  // namespace plexus_ransac_euclidean

PLEXUS_PLUGIN(plexus_ransac_euclidean::manifest)
