// fusion.users (seed 001), on the master: the user clouds of every camera matched by their floor
// positions (0.4 m), concatenated and voxel-filtered into one cloud per person, with stable ids,
// at a fixed rate. The algorithm is components/fusion/core.
#include <algorithm>
#include <optional>
#include <stdexcept>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "components/fusion/core/user_fusion.hpp"
#include "idl/fastdds/perception.h"

namespace ptg::component {
namespace {

constexpr TimeNs kWarnEveryNs = 5'000'000'000;
constexpr std::size_t kMaxPeople = 16;    // HumanClouds' bound
constexpr std::size_t kMaxPoints = 8192;  // BoundedPoints' bound

// The component's params: the core's config, and what the adapter itself uses.
struct UsersFusionParams {
  fusion::FusionConfig core;
  double rate_hz = 10.0;
  std::int64_t max_people = 4;
  std::string frame = "world";
};

const ParamTable<UsersFusionParams>& users_fusion_params() {
  using P = UsersFusionParams;
  static const auto table =
      ParamTable<P>()
          .param("rate_hz", &P::rate_hz, "Hz", {1, 60}, "output rate")
          .param("max_people", &P::max_people, "", {1, 16}, "people in the room, for sizing")
          .param(
              "correspondence_m", [](P & p) -> auto& { return p.core.correspondence_m; }, "m",
              {0.05, 2}, "centroids closer than this are one person")
          .param(
              "voxel_m", [](P & p) -> auto& { return p.core.voxel_m; }, "m", {0.001, 0.1},
              "voxel grid of the fused cloud")
          .param(
              "id_match_m", [](P & p) -> auto& { return p.core.id_match_m; }, "m", {0.05, 3},
              "a person keeps its id within this")
          .param(
              "max_age_s", [](P & p) -> auto& { return p.core.max_age_s; }, "s", {0.05, 10},
              "a camera's users older than this are left out (a vanished host)")
          .text("frame", &P::frame, {}, "frame of the clouds");
  return table;
}

const fusion::FusionConfig& checked(const fusion::FusionConfig& c) {
  if (const auto problems = c.problems(); !problems.empty()) {
    throw std::invalid_argument("params: " + problems.front());
  }
  return c;
}

constexpr In<msg::HumanClouds> kUsers{"users"};
constexpr Out<msg::HumanClouds> kFused{"fused"};

class UsersFusion final : public Component {
 public:
  explicit UsersFusion(Setup& setup)
      : UsersFusion(setup, users_fusion_params().from(setup.params())) {}
  UsersFusion(Setup& setup, const UsersFusionParams& p)
      : fusion_(checked(p.core)), frame_(p.frame) {
    setup.on(kUsers, [this](const msg::HumanClouds& c, Context& ctx) { on_users(c, ctx); });
    setup.every(period_of(p.rate_hz), [this](TimeNs at, Context& ctx) { emit(at, ctx); });
  }

  void stop(Context& ctx) override {
    const auto& s = fusion_.stats();
    ctx.log(LogLevel::kInfo,
            std::to_string(s.messages) + " messages, " + std::to_string(s.users_in) +
                " users fused into " + std::to_string(s.persons_out) + " persons (" +
                std::to_string(s.ids_created) + " ids); refused: " + std::to_string(refused_) +
                " messages, " + std::to_string(s.out_of_order) + " out of order, " +
                std::to_string(s.invalid_users) + " invalid users; " +
                std::to_string(s.stale_cameras) + " stale cameras left out");
  }

 private:
  void on_users(const msg::HumanClouds& clouds, Context& ctx) {
    if (std::string(msgs::frame_id(clouds)) != frame_) {
      ++refused_;
      warn(ctx, "user clouds from " + std::string(msgs::source(clouds)) + " in frame '" +
                    std::string(msgs::frame_id(clouds)) + "' refused: expected '" + frame_ + "'");
      return;
    }
    fusion::CameraUsers users;
    users.camera = std::string(msgs::source(clouds));
    users.stamp_ns = clouds.header().stamp_ns();
    for (const auto& c : clouds.items()) {
      const auto& pts = c.points();
      if (pts.x().size() != pts.y().size() || pts.x().size() != pts.z().size()) {
        ++refused_;
        warn(ctx, "a user cloud from " + users.camera + " has unequal x, y, z sizes: dropped");
        continue;
      }
      fusion::CameraUser u;
      u.floor_centroid = {c.centroid().x(), c.centroid().y(), 0};
      u.cloud.reserve(pts.x().size());
      for (std::size_t i = 0; i < pts.x().size(); ++i) {
        u.cloud.emplace_back(pts.x()[i], pts.y()[i], pts.z()[i]);
      }
      users.users.push_back(std::move(u));
    }
    fusion_.add(users);
  }

  void emit(TimeNs at, Context& ctx) {
    const auto persons = fusion_.fuse(at);
    msg::HumanClouds out;
    // The acquisition stamp of what was fused (the newest contributing depth frame), not the
    // tick: the ToF propagator matches each cloud to the ToF frame of that instant.
    std::int64_t stamp = 0;
    for (const auto& p : persons) stamp = std::max(stamp, p.stamp_ns);
    out.header().stamp_ns(persons.empty() ? at : stamp);
    msgs::set_frame_id(out, frame_);
    for (std::size_t i = 0; i < persons.size() && i < kMaxPeople; ++i) {
      const auto& p = persons[i];
      msg::HumanCloud c;
      c.person_id(p.id);
      c.voxel_m(static_cast<float>(fusion_.config().voxel_m));
      c.centroid().x(p.centroid.x());
      c.centroid().y(p.centroid.y());
      c.centroid().z(p.centroid.z());
      const std::size_t n = std::min(p.cloud.size(), kMaxPoints);
      for (std::size_t k = 0; k < n; ++k) {
        // An even subsample when the 5 mm cloud holds more points than a message may.
        const auto& q = p.cloud[k * p.cloud.size() / n];
        c.points().x().push_back(q.x());
        c.points().y().push_back(q.y());
        c.points().z().push_back(q.z());
      }
      out.items().push_back(std::move(c));
    }
    ctx.emit(kFused, std::move(out));
  }

  void warn(Context& ctx, const std::string& text) {
    if (warned_at_ != 0 && ctx.now_ns() - warned_at_ < kWarnEveryNs) return;
    warned_at_ = ctx.now_ns();
    ctx.log(LogLevel::kWarning, text + " (" + std::to_string(refused_) + " so far)");
  }

  fusion::UserFusion fusion_;
  std::string frame_;
  std::uint64_t refused_ = 0;
  TimeNs warned_at_ = 0;
};

Contract fusion_users() {
  return Contract("fusion.users",
                  "users of several cameras matched at 0.4 m, concatenated, voxel-filtered")
      .input(kUsers, "per-camera user clouds, world frame")
      .output(
          kFused,
          [](const Params& params, const InputTraffic&) {
            const auto p = users_fusion_params().from(params);
            // At most 8192 points of 12 bytes per person (the message's bound).
            return Traffic{traffic::kHeaderBytes + static_cast<double>(p.max_people) * 8192 * 12,
                           p.rate_hz};
          },
          "one cloud per person (stable ids), at most 8192 points each")
      .params(users_fusion_params())
      .implementation<UsersFusion>();
}

}  // namespace

PTG_REGISTER_COMPONENT(fusion_users)

}  // namespace ptg::component
