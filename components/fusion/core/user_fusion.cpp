#include "components/fusion/core/user_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "components/util/core/voxel_grid.hpp"

namespace ptg::fusion {

namespace {

void require(std::vector<std::string>& problems, bool ok, const std::string& text) {
  if (!ok) problems.push_back(text);
}

bool positive(double v) {
  return std::isfinite(v) && v > 0.0;
}

constexpr double kNsPerS = 1e9;

// A pair of candidates at some distance, ordered for greedy nearest-first matching (ties broken
// by the indices, so the result does not depend on the sort's stability).
struct Pair {
  double distance;
  std::size_t a;
  std::size_t b;
  bool operator<(const Pair& o) const {
    return std::tie(distance, a, b) < std::tie(o.distance, o.a, o.b);
  }
};

}  // namespace

std::vector<std::string> FusionConfig::problems() const {
  std::vector<std::string> p;
  require(p, positive(correspondence_m), "correspondence_m must be > 0 m");
  require(p, positive(voxel_m), "voxel_m must be > 0 m");
  require(p, positive(id_match_m), "id_match_m must be > 0 m");
  require(p, std::isfinite(id_hold_s) && id_hold_s >= 0.0, "id_hold_s must be >= 0 s");
  require(p, positive(max_age_s), "max_age_s must be > 0 s");
  require(p, max_points_per_user >= 1, "max_points_per_user must be >= 1");
  return p;
}

UserFusion::UserFusion(const FusionConfig& config) : config_(config) {
  const auto problems = config_.problems();
  if (problems.empty()) return;
  std::string text = "user fusion configuration:";
  for (const auto& p : problems) text += " " + p + ";";
  throw std::invalid_argument(text);
}

void UserFusion::add(const CameraUsers& users) {
  const auto it = latest_.find(users.camera);
  if (it != latest_.end() && users.stamp_ns < it->second.stamp_ns) {
    ++stats_.out_of_order;
    return;
  }
  ++stats_.messages;
  CameraUsers kept;
  kept.camera = users.camera;
  kept.stamp_ns = users.stamp_ns;
  kept.users.reserve(users.users.size());
  for (const auto& u : users.users) {
    if (!u.floor_centroid.head<2>().allFinite()) {
      ++stats_.invalid_users;
      continue;
    }
    kept.users.push_back(u);
  }
  latest_[users.camera] = std::move(kept);
}

std::vector<FusedPerson> UserFusion::fuse(std::int64_t now_ns) {
  ++stats_.fuse_calls;

  // The users of the cameras that are fresh enough, in camera-name order.
  struct Entry {
    std::size_t camera;
    const CameraUsers* frame;
    const CameraUser* user;
    Eigen::Vector2d xy;
  };
  std::vector<Entry> entries;
  std::vector<const CameraUsers*> cameras;
  const auto max_age_ns = static_cast<std::int64_t>(config_.max_age_s * kNsPerS);
  for (const auto& [name, frame] : latest_) {
    if (now_ns - frame.stamp_ns > max_age_ns) {
      ++stats_.stale_cameras;
      continue;
    }
    const std::size_t c = cameras.size();
    cameras.push_back(&frame);
    for (const auto& u : frame.users) {
      entries.push_back({c, &frame, &u, u.floor_centroid.head<2>()});
    }
  }
  stats_.users_in += entries.size();

  // Correspondence (seed 001 section 2.6.5) as an assignment solved greedily, nearest first:
  // every user starts as its own person; pairs of users of different cameras within
  // correspondence_m are taken in ascending distance, and the two persons merge when they share
  // no camera (one user per camera per person: two people standing close in one camera stay
  // two) and every pair of their users is within correspondence_m (complete linkage, so that a
  // chain of users 0.4 m apart cannot pull in someone 1 m away). Not a global optimum, but with
  // people usually well over 0.4 m apart the nearest-first choice is the obvious one.
  const std::size_t n = entries.size();
  std::vector<std::size_t> person_of(n);
  std::iota(person_of.begin(), person_of.end(), std::size_t{0});
  std::vector<std::vector<std::size_t>> members(n);
  for (std::size_t i = 0; i < n; ++i) members[i] = {i};
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (entries[i].camera == entries[j].camera) continue;
      const double d = (entries[i].xy - entries[j].xy).norm();
      if (d <= config_.correspondence_m) pairs.push_back({d, i, j});
    }
  }
  std::sort(pairs.begin(), pairs.end());
  const auto within = [&](std::size_t a, std::size_t b) {
    return (entries[a].xy - entries[b].xy).norm() <= config_.correspondence_m;
  };
  for (const Pair& pair : pairs) {
    const std::size_t pa = person_of[pair.a];
    const std::size_t pb = person_of[pair.b];
    if (pa == pb) continue;
    bool ok = true;
    for (const std::size_t x : members[pa]) {
      for (const std::size_t y : members[pb]) {
        if (entries[x].camera == entries[y].camera || !within(x, y)) ok = false;
      }
    }
    if (!ok) continue;
    for (const std::size_t y : members[pb]) {
      person_of[y] = pa;
      members[pa].push_back(y);
    }
    members[pb].clear();
    ++stats_.merged_users;
  }

  // Concatenation and voxel grid (seed 001 section 2.6.6).
  std::vector<FusedPerson> persons;
  std::vector<Eigen::Vector3f> concatenated;
  for (std::size_t p = 0; p < n; ++p) {
    if (members[p].empty()) continue;
    FusedPerson person;
    concatenated.clear();
    Eigen::Vector2d mean_xy = Eigen::Vector2d::Zero();
    for (const std::size_t e : members[p]) {
      const Entry& entry = entries[e];
      const auto& cloud = entry.user->cloud;
      mean_xy += entry.xy;
      person.cameras.push_back(entry.frame->camera);
      person.stamp_ns = std::max(person.stamp_ns, entry.frame->stamp_ns);
      const std::size_t cap = config_.max_points_per_user;
      if (cloud.size() <= cap) {
        concatenated.insert(concatenated.end(), cloud.begin(), cloud.end());
      } else {
        stats_.points_cut += cloud.size() - cap;
        for (std::size_t k = 0; k < cap; ++k) concatenated.push_back(cloud[k * cloud.size() / cap]);
      }
    }
    std::sort(person.cameras.begin(), person.cameras.end());
    mean_xy /= static_cast<double>(members[p].size());
    person.cloud = geometry::voxel_grid(concatenated, static_cast<float>(config_.voxel_m)).points;
    if (person.cloud.empty()) {
      // No points (or none finite): the users' own floor centroids are all there is.
      person.centroid = Eigen::Vector3d(mean_xy.x(), mean_xy.y(), 0.0);
    } else {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const auto& q : person.cloud) sum += q.cast<double>();
      person.centroid = sum / static_cast<double>(person.cloud.size());
    }
    person.floor_centroid = Eigen::Vector3d(person.centroid.x(), person.centroid.y(), 0.0);
    persons.push_back(std::move(person));
  }

  // Persistent ids: nearest first against the persons of earlier calls seen within id_hold_s.
  const auto hold_ns = static_cast<std::int64_t>(config_.id_hold_s * kNsPerS);
  std::erase_if(known_, [&](const Known& k) { return now_ns - k.last_seen_ns > hold_ns; });
  std::vector<Pair> id_pairs;
  for (std::size_t i = 0; i < persons.size(); ++i) {
    for (std::size_t j = 0; j < known_.size(); ++j) {
      const double d = (persons[i].floor_centroid.head<2>() - known_[j].position).norm();
      if (d <= config_.id_match_m) id_pairs.push_back({d, i, j});
    }
  }
  std::sort(id_pairs.begin(), id_pairs.end());
  std::vector<bool> person_done(persons.size(), false);
  std::vector<bool> known_done(known_.size(), false);
  for (const Pair& pair : id_pairs) {
    if (person_done[pair.a] || known_done[pair.b]) continue;
    person_done[pair.a] = true;
    known_done[pair.b] = true;
    persons[pair.a].id = known_[pair.b].id;
    known_[pair.b].position = persons[pair.a].floor_centroid.head<2>();
    known_[pair.b].last_seen_ns = now_ns;
  }
  for (std::size_t i = 0; i < persons.size(); ++i) {
    if (person_done[i]) continue;
    persons[i].id = next_id_++;
    ++stats_.ids_created;
    known_.push_back({persons[i].id, persons[i].floor_centroid.head<2>(), now_ns});
  }
  std::sort(persons.begin(), persons.end(),
            [](const FusedPerson& a, const FusedPerson& b) { return a.id < b.id; });
  stats_.persons_out += persons.size();
  return persons;
}

}  // namespace ptg::fusion
