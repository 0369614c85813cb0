/// @file oracle.hpp  The oracle teacher (`train.teacher: oracle`, `drqn-eval --policy oracle`):
/// a planner on the simulator's ground-truth map. It sees every obstacle of the room, seen by
/// the camera or not, so it teaches moves the student may not be able to infer; it is the
/// upper bound of what a teacher can show. With `unseen_margin` it keeps a wider berth from
/// the obstacles the student's costmap does not show, so its moves are ones the student could
/// have chosen; with `route: seen` its way is planned on what the costmap has shown.
#pragma once

#include "drqn/nav/control/policy.hpp"
#include "drqn/sim/env.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace drqn::nav {

/// What the oracle's route (its field) knows of the room.
enum class OracleRoute {
  Truth,  ///< every obstacle, from the start
  Seen,   ///< the walls, and each obstacle part once the student's costmap has shown it
};

/// Whose turn the oracle's commit keeps.
enum class OracleCommit {
  Turn,   ///< the robot's: the observation's ω (the driver's last action)
  Label,  ///< its own: the sense of its previous label this episode, whoever drove
};

/// Parameters of the oracle (the defaults are the teacher's).
struct OracleConfig {
  double cell_m = 0.05;            ///< resolution of the ground-truth grid
  double margin_m = 0.02;          ///< a pose with less clearance than this counts as blocked
  double soft_m = 0.40;            ///< clearance below which a cell costs more to cross
  double clearance_weight = 4.0;   ///< extra cost per metre at zero clearance (quadratic in soft_m - clearance)
  double lookahead_m = 1.0;        ///< the pursued point lies this far down the field's descent
  double horizon_s = 0.6;          ///< an action is held this long and must stay clear
  double heading_weight = 0.15;    ///< fallback: cost per radian between end heading and descent, m
  /// Clearance an action's held path must keep from the edges of true obstacles that the
  /// student's costmap does not show as OBSTACLE (unknown, or missed), m; 0: all obstacles alike.
  double unseen_margin_m = 0.0;
  /// What its field is planned on. Seen: the route is replanned whenever the costmap shows a
  /// part not shown before (the clearance of its held paths stays the whole truth), so its choice
  /// of way rests on what the student has been shown.
  OracleRoute route = OracleRoute::Truth;
  /// Where the robot turns one way and the oracle's choice turns the other, it keeps the turn's
  /// sense when the best clear action that does scores within this much of the choice (the
  /// fallback's score: field at the end of the held path plus heading_weight times its heading
  /// error), m; 0: never. Its labels then follow from the student's own input (its ω) where two
  /// ways round are nearly as good, instead of flipping with the pose.
  double commit_m = 0.0;
  /// Whose turn commit keeps: the robot's (its ω), or the oracle's own previous label's, so that
  /// a student that swings is not told to go on the way it has just swung.
  OracleCommit commit_on = OracleCommit::Turn;
  /// Margins of its labels (train.teacher: oracle): an action's margin in the student's
  /// large-margin loss is the full one when its held path is not clear, else its score's excess
  /// over the label's (the fallback's score) over this many metres, capped at the full one; 0:
  /// plain labels, every other action by the full margin.
  double margin_scale_m = 0.0;
  void validate() const;           ///< throws Error naming the field
  /// The keys of `oracle:` in a training config and of `drqn-eval --set oracle.KEY=V`; absent
  /// keys keep their defaults; unknown keys and bad values throw Error naming them.
  static OracleConfig fromYaml(const YAML::Node& node);
  /// The key table (core/keys.hpp).
  template <class V>
  static void visitKeys(OracleConfig& c, V& v) {
    v("cell", c.cell_m, "m", "resolution of the ground-truth grid");
    v("margin", c.margin_m, "m", "clearance an action's held path must keep from every obstacle");
    v("soft", c.soft_m, "m", "clearance below which a cell costs more to cross");
    v("clearance_weight", c.clearance_weight, "", "extra cost per metre at zero clearance");
    v("lookahead", c.lookahead_m, "m", "distance of the pursued point down the field");
    v("horizon", c.horizon_s, "s", "how long an action is held in the clearance check");
    v("heading_weight", c.heading_weight, "m/rad", "fallback: cost of the end heading's error");
    v("unseen_margin", c.unseen_margin_m, "m", "clearance kept from obstacles the costmap does not show");
    v.choice("route", c.route, {{"truth", OracleRoute::Truth}, {"seen", OracleRoute::Seen}},
             "what the field is planned on: every obstacle, or the walls and the parts the costmap has shown");
    v("commit", c.commit_m, "m", "score slack within which the oracle keeps the robot's current turn sense");
    v.choice("commit_on", c.commit_on, {{"turn", OracleCommit::Turn}, {"label", OracleCommit::Label}},
             "whose turn commit keeps: the robot's (its ω) or the oracle's previous label's");
    v("margin_scale", c.margin_scale_m, "m", "score excess over the label's that earns an action the full margin (0: plain labels)");
  }
};

/// Cost-to-go on the ground truth: a Dijkstra field from the goal over a grid of the arena whose
/// cells cost more near obstacles (every primitive overlapping the robot's height, the walls
/// included; obstacles taken where they stand at the episode's start; with route Seen, the walls
/// and the parts shown so far, the field rebuilt when one is first shown). Each step it pursues the
/// point lookahead_m down the field's steepest descent with the straight-to-goal rule
/// (GreedyGoalPolicy::actionToward), or of points a half and a quarter as far when that action,
/// held for horizon_s, would come closer than margin_m to an obstacle. When none is clear, it takes the clear action that ends lowest on the field plus
/// heading_weight times the angle between its end heading and the field's descent there. With
/// commit, a choice that reverses the robot's turn (commit_on: label, its previous label's) gives way to the best action turning on, when
/// that scores within commit_m of it.
class OraclePolicy : public Policy {
 public:
  explicit OraclePolicy(const OracleConfig& config = {});

  /// The environment whose ground truth it reads; it must outlive the policy's use. reset()
  /// builds the field of its current episode, act() reads its pose.
  void attach(const sim::Env* env) { env_ = env; }
  void reset() override;
  /// The action for the attached environment's pose (of the observation only its ω is read, by
  /// commit). Throws
  /// Error when no environment is attached.
  int act(const perception::Observation& observation) override;
  std::unique_ptr<Policy> clone() const override;
  std::string name() const override { return "oracle"; }

  /// Cost-to-go from (x, y) (world frame, m), bilinear between cell centres; +inf off the grid
  /// or on a blocked cell. Valid after reset().
  double costToGo(double x_m, double y_m) const;
  /// Whether `action`, held for horizon_s from the attached environment's pose, keeps the
  /// clearance the oracle's own choices keep (margin_m, or what the robot has now when that is
  /// less) from every true obstacle. Valid after reset().
  bool isClear(int action) const;
  /// The margins of the last act()'s label (at the same pose), one byte per action, 255 = the
  /// full margin: 0 for the label, 255 for an action that is not clear, else the action's score
  /// less the label's (the best clear score when the label is not clear), over margin_scale_m,
  /// in [0, 1] · 255. Throws Error when no act() came before or margin_scale_m is 0.
  void labelMargins(int label, std::uint8_t* out) const;
  /// Clearance of the robot's boundary at (x, y) (nearest cell), m; negative: a collision.
  double clearanceAt(double x_m, double y_m) const;

 private:
  // The clearance its held paths must keep from `pose`: margin_m, or what the robot has when less.
  double need(const core::Pose2D& pose) const;
  double fieldAt(double x, double y) const;  // costToGo with blocked cells at a large finite value
  // Lowers `grid` (per cell clearance, m) to the clearance from primitive p.
  void addClearance(std::vector<float>& grid, const sim::Primitive& p) const;
  // The Dijkstra field from the goal over a clearance grid.
  void buildField(const std::vector<float>& clearance);
  // Route Seen: marks the primitives the costmap now shows; true when any is new.
  bool learnShown();
  double descentBearing(double x, double y) const;
  // The action without the commit rule: pursuit down the field, else the fallback's best.
  int choose(const core::Pose2D& pose, double need, double need_unseen) const;
  // The fallback's score of `action` held for horizon_s (inf when its path is not clear), and of
  // a held path's end pose.
  double score(const core::Pose2D& pose, int action, double need, double need_unseen) const;
  // The commit rule: `choice`, or the best action turning as w_now does when within commit_m.
  int commit(const core::Pose2D& pose, int choice, double need, double need_unseen, double w_now) const;
  double endScore(const core::Pose2D& end) const;
  std::array<double, 2> lookaheadPoint(double x, double y, double length_m) const;
  // The lowest clearance along `action` held for horizon_s from `pose`; its end pose into `end`
  // and the lowest clearance from the unshown obstacle edges into `unseen` (when not null).
  double pathClearance(const core::Pose2D& pose, int action, core::Pose2D* end, double* unseen = nullptr) const;
  // Collects into unseen_ the obstacle edge cells near `pose` the costmap does not show.
  void collectUnseen(const core::Pose2D& pose);
  double unseenClearance(double x_m, double y_m) const;

  OracleConfig config_;
  const sim::Env* env_ = nullptr;
  double last_need_ = kNoAct, last_need_unseen_ = 0.0;  // act()'s clearances, for labelMargins
  double last_label_w_ = 0.0;  // ω of act()'s last label this episode (commit_on: label)
  static constexpr double kNoAct = -1e300;
  int nx_ = 0, ny_ = 0;
  double x0_ = 0.0, y0_ = 0.0;    // the grid's lower-left corner
  double block_value_ = 0.0;      // what fieldAt gives a blocked cell
  std::vector<float> clearance_;  // per cell, m
  std::vector<std::uint8_t> edge_;  // per cell: 1 on an obstacle's edge (inside, with a free neighbour)
  std::vector<std::array<double, 2>> unseen_;  // centres of the edge cells near the robot not shown
  std::vector<double> field_;     // per cell, m of weighted path; inf: blocked or unreachable
  std::vector<float> route_clearance_;  // route Seen: clearance from the walls and the shown parts
  std::vector<std::uint8_t> shown_;     // route Seen: per primitive, 1 once shown (walls: from the start)
};

}  // namespace drqn::nav
