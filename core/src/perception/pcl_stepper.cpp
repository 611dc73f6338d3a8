// The tracking step with PCL's generic, unorganised components: the cloud as a point list, a kd-tree
// for the crop, NormalEstimation and BoundaryEstimation on the crop. The same steps as the
// organised stepper; the reference it is benchmarked against (and a selectable backend).
#include "hs/perception/hand_tracker.hpp"
#include "organized.hpp"

#include <pcl/features/boundary.h>
#include <pcl/features/normal_3d.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

namespace hs {

namespace {

class PclStepper final : public TrackStepper {
 public:
  TrackStep step(const PointCloud& cloud, const SelfFilter& filter, const Vec3& seed, const HandTrackerParams& p,
                 const std::optional<Vec3>& body) override {
    TrackStep out;
    // the whole cloud in the base frame, without the invalid points
    const Eigen::Isometry3f to_base = cloud.camera_pose.cast<float>();
    auto all = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    all->reserve(cloud.points.size());
    for (const auto& pc : cloud.points) {
      if (!std::isfinite(pc.z())) continue;
      const Eigen::Vector3f q = to_base * pc;
      all->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
    }
    if (all->empty()) return out;
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(all);
    const pcl::PointXYZ s(static_cast<float>(seed.x()), static_cast<float>(seed.y()), static_cast<float>(seed.z()));
    std::vector<int> idx;
    std::vector<float> d2;
    tree.radiusSearch(s, static_cast<float>(p.crop_radius), idx, d2);
    auto crop = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (int i : idx) {
      const auto& q = (*all)[static_cast<std::size_t>(i)];
      if (filter.inside(Eigen::Vector3f(q.x, q.y, q.z))) {
        ++out.filtered_points;
        continue;
      }
      crop->push_back(q);
    }
    if (crop->size() < 3) return out;
    auto search = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setInputCloud(crop);
    ne.setSearchMethod(search);
    ne.setRadiusSearch(p.neighbour_radius);
    auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
    ne.compute(*normals);
    pcl::BoundaryEstimation<pcl::PointXYZ, pcl::Normal, pcl::Boundary> be;
    be.setInputCloud(crop);
    be.setInputNormals(normals);
    be.setSearchMethod(search);
    be.setRadiusSearch(p.neighbour_radius);
    be.setAngleThreshold(static_cast<float>(p.boundary_angle));
    pcl::PointCloud<pcl::Boundary> boundary;
    be.compute(boundary);
    // second crop and mean shift, as in the organised stepper
    std::vector<Eigen::Vector3f> points(crop->size());
    std::vector<char> use(crop->size(), 0);
    const Eigen::Vector3f sv = seed.cast<float>();
    const float inner2 = static_cast<float>(p.inner_radius * p.inner_radius);
    int inner = 0;
    for (std::size_t i = 0; i < crop->size(); ++i) {
      points[i] = Eigen::Vector3f((*crop)[i].x, (*crop)[i].y, (*crop)[i].z);
      const bool in = (points[i] - sv).squaredNorm() <= inner2;
      inner += in;
      // a point without a valid normal (too few neighbours) counts as boundary, as in the organised stepper
      const bool edge = boundary[i].boundary_point != 0 || !std::isfinite((*normals)[i].normal_x);
      use[i] = in && edge;
    }
    int support = 0;
    const Eigen::Vector3f x = perception::mean_shift(points, use, sv, static_cast<float>(p.mean_shift_radius),
                                                     p.mean_shift_iterations, support);
    out.crop_points = inner;
    out.boundary_points = support;
    out.position = perception::refine_centre(points, x, static_cast<float>(p.centre_radius), body,
                                             static_cast<float>(p.tip_length))
                       .cast<double>();
    out.ok = support >= p.min_points;
    return out;
  }
};

}  // namespace

std::unique_ptr<TrackStepper> make_pcl_stepper() { return std::make_unique<PclStepper>(); }

}  // namespace hs
