// The robot model: any URDF loaded with urdfdom into links, joints, limits and geometry (visual and
// collision, meshes read through assimp), with kinematic chains built through kdl_parser / KDL and
// evaluated by our own compact forward kinematics (see chain.hpp).
//
// Joint vectors: the model's variables are its actuated joints (revolute, continuous, prismatic that
// do not mimic another joint), in URDF tree order; `variable_names()` lists them. Mimic joints follow
// their master (q = multiplier * q_master + offset). Link poses are in the root link's frame.
#pragma once

#include "hs/common/math.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

class KinematicChain;

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };
std::string_view to_string(JointType type);

struct JointLimits {
  double lower = 0.0;     ///< [rad | m]; -inf for continuous joints
  double upper = 0.0;     ///< [rad | m]; +inf for continuous joints
  double velocity = 0.0;  ///< [rad/s | m/s]; 0 = not given
  double effort = 0.0;    ///< [Nm | N]
};

struct Mimic {
  int master = -1;  ///< joint index of the master
  double multiplier = 1.0;
  double offset = 0.0;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Iso3 origin = Iso3::Identity();  ///< child joint frame in the parent link frame (q = 0)
  Vec3 axis = Vec3::UnitX();       ///< in the joint frame, unit length
  JointLimits limits;
  std::optional<Mimic> mimic;
  int variable = -1;  ///< index in the model's joint vector; -1 for fixed and mimic joints
};

/// Triangle mesh in a link's geometry frame (already scaled).
struct MeshData {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> normals;  ///< per vertex (same size as vertices)
  std::vector<std::uint32_t> indices;    ///< three per triangle
  Eigen::AlignedBox3f bounds;
};

enum class ShapeType { kBox, kCylinder, kSphere, kMesh };

struct Shape {
  ShapeType type = ShapeType::kBox;
  /// box: full sizes x, y, z; cylinder: (radius, length, -) along z; sphere: (radius, -, -)
  Vec3 size = Vec3::Zero();
  std::shared_ptr<const MeshData> mesh;  ///< for kMesh
  std::string mesh_file;                 ///< as written in the URDF (for messages and clients)
  Iso3 origin = Iso3::Identity();        ///< in the link frame
  Eigen::Vector4f rgba{0.7f, 0.7f, 0.7f, 1.0f};  ///< visual colour
  bool stand_in = false;  ///< a primitive replacing a mesh that could not be loaded

  /// Radius of a sphere around origin.translation() enclosing the shape.
  double bounding_radius() const;
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< -1 for the root
  std::vector<int> child_joints;
  std::vector<Shape> visuals;
  std::vector<Shape> collisions;
};

class RobotModel {
 public:
  /// Loads a URDF file; meshes relative to its folder (or package://NAME/ found above it). A mesh
  /// that cannot be read becomes a stand-in primitive and a warning. A broken URDF throws
  /// InputError naming the file (and the line where it can be found).
  static RobotModel load_file(const std::filesystem::path& urdf, std::vector<std::string>* warnings = nullptr);
  static RobotModel load_string(std::string_view xml, const std::string& source_name,
                                const std::filesystem::path& mesh_root, std::vector<std::string>* warnings = nullptr);

  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;
  ~RobotModel();

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  const std::string& urdf_xml() const { return xml_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  int root_link() const { return 0; }

  std::optional<int> link_index(std::string_view name) const;
  std::optional<int> joint_index(std::string_view name) const;
  /// Index of link `name`; throws InputError when the model has no such link.
  int require_link(std::string_view name) const;

  int num_variables() const { return static_cast<int>(variables_.size()); }
  const std::vector<std::string>& variable_names() const { return variable_names_; }
  std::optional<int> variable_index(std::string_view joint_name) const;
  const JointLimits& variable_limits(int variable) const;
  /// Joint index of each variable.
  const std::vector<int>& variable_joints() const { return variables_; }

  /// All zeros, clamped into each joint's limits.
  VecX zero_state() const;
  /// Clamps into the position limits.
  VecX clamp(const VecX& q) const;
  /// Variables of the joints below `link` (and of its parent joint when `with_parent_joint`).
  std::vector<int> subtree_variables(int link, bool with_parent_joint) const;
  /// Value of any (also mimic) joint for a joint vector.
  double joint_value(const VecX& q, int joint) const;

  /// Poses of all links in the root frame (out is resized to links().size()).
  void link_poses(const VecX& q, std::vector<Iso3>& out) const;
  /// Pose of one link relative to another (`from` defaults to the root).
  Iso3 relative_pose(const VecX& q, int link, int from = 0) const;

  /// The chain from link `root` to link `tip` (tip must lie below root). Throws InputError.
  KinematicChain chain(std::string_view root, std::string_view tip) const;

  /// True when b is a's parent or child link, or they are joined only by fixed joints or by links
  /// without collision geometry (so they can never be checked against each other sensibly).
  bool adjacent(int link_a, int link_b) const;

  struct Impl;  // KDL tree and other library state (robot_model.cpp)
  const Impl& impl() const { return *impl_; }

 private:
  RobotModel();

  std::string name_;
  std::string source_;
  std::string xml_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;      ///< parents before children
  std::vector<int> variables_;     ///< joint index per variable
  std::vector<std::string> variable_names_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hs
