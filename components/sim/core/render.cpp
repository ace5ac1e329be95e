#include "components/sim/core/render.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace ptg::sim {

namespace {

using Vec3 = Eigen::Vector3f;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr Rgb kSkin{220, 170, 140};
constexpr Rgb kMarkerWhite{235, 235, 235};
constexpr Rgb kMast{120, 120, 125};

struct Primitive {
  enum class Kind { kCapsule, kBox } kind = Kind::kCapsule;
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();  // capsule axis
  float radius = 0;
  Vec3 centre = Vec3::Zero();                              // box
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();  // world_R_box
  Vec3 half = Vec3::Zero();
  Rgb colour{128, 128, 128};
  float reflectivity = 0.5F;
  std::uint16_t label = label::kNothing;
  bool marker = false;  // textured with the cube's tags
  Vec3 bound_centre = Vec3::Zero();
  float bound_radius = 0;
};

Primitive capsule(const Capsule& c, Rgb colour, double reflectivity, std::uint16_t l) {
  Primitive p;
  p.kind = Primitive::Kind::kCapsule;
  p.a = c.a.cast<float>();
  p.b = c.b.cast<float>();
  p.radius = static_cast<float>(c.radius);
  p.colour = colour;
  p.reflectivity = static_cast<float>(reflectivity);
  p.label = l;
  p.bound_centre = (p.a + p.b) / 2;
  p.bound_radius = (p.b - p.a).norm() / 2 + p.radius;
  return p;
}

Primitive box(const Eigen::Vector3d& centre, const Eigen::Matrix3d& rotation,
              const Eigen::Vector3d& size, Rgb colour, double reflectivity, std::uint16_t l) {
  Primitive p;
  p.kind = Primitive::Kind::kBox;
  p.centre = centre.cast<float>();
  p.rotation = rotation.cast<float>();
  p.half = (size / 2).cast<float>();
  p.colour = colour;
  p.reflectivity = static_cast<float>(reflectivity);
  p.label = l;
  p.bound_centre = p.centre;
  p.bound_radius = p.half.norm();
  return p;
}

struct Hit {
  float t = kInf;
  Vec3 normal = Vec3::Zero();
  int axis = 0;               // box: the face's axis
  float sign = 1;             // box: the face's side
  Vec3 local = Vec3::Zero();  // box: hit point in the box frame
};

// Nearest positive hit of a capsule (cylinder with hemispherical ends) before `t_max`. The ray
// is o + t d with |d| = 1; the capsule is the set of points within r of segment ab. In double:
// a ray almost along the axis (a camera looking down on a standing person) cancels in float.
bool hit_capsule(const Primitive& p, const Vec3& of, const Vec3& df, float t_max, Hit& hit) {
  using V = Eigen::Vector3d;
  // The float ray is unit to 1e-7 only; at the silhouette that error exceeds the discriminant.
  const V o = of.cast<double>(), d = df.cast<double>().normalized();
  const V a = p.a.cast<double>(), b = p.b.cast<double>();
  const V ab = b - a;
  const V ao = o - a;
  const double ab2 = ab.squaredNorm();
  const double r2 = static_cast<double>(p.radius) * p.radius;
  constexpr double kInfD = std::numeric_limits<double>::infinity();
  auto sphere = [&](const V& c) {
    const V oc = o - c;
    const double q = oc.dot(d);
    const double h = q * q - (oc.squaredNorm() - r2);
    if (h < 0) return kInfD;
    const double t = -q - std::sqrt(h);
    return t > 1e-4 ? t : kInfD;
  };
  double t = kInfD;
  V axis_point = a;
  if (ab2 > 1e-12) {
    // Infinite cylinder around ab, then clip to the segment; the caps are spheres at a and b.
    const double ab_d = ab.dot(d), ab_ao = ab.dot(ao);
    const double qa = ab2 - ab_d * ab_d;
    const double qb = ab2 * ao.dot(d) - ab_ao * ab_d;
    const double qc = ab2 * ao.squaredNorm() - ab_ao * ab_ao - r2 * ab2;
    const double h = qb * qb - qa * qc;
    if (qa > 1e-12 && h >= 0) {
      const double tc = (-qb - std::sqrt(h)) / qa;
      const double along = ab_ao + tc * ab_d;  // position along ab, times |ab|
      if (tc > 1e-4 && along > 0 && along < ab2) {
        t = tc;
        axis_point = a + ab * (along / ab2);
      }
    }
    if (t == kInfD) {
      const double ta = sphere(a), tb = sphere(b);
      t = std::min(ta, tb);
      axis_point = ta < tb ? a : b;
    }
  } else {
    t = sphere(a);
  }
  if (!(t < static_cast<double>(t_max))) return false;
  hit.t = static_cast<float>(t);
  hit.normal = (o + d * t - axis_point).normalized().cast<float>();
  return true;
}

bool hit_box(const Primitive& p, const Vec3& o, const Vec3& d, float t_max, Hit& hit) {
  const Vec3 lo = p.rotation.transpose() * (o - p.centre);
  const Vec3 ld = p.rotation.transpose() * d;
  float t_near = -kInf, t_far = kInf;
  int axis = 0;
  float sign = 1;
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(ld[k]) < 1e-12F) {
      if (std::fabs(lo[k]) > p.half[k]) return false;
      continue;
    }
    const float t1 = (-p.half[k] - lo[k]) / ld[k];
    const float t2 = (p.half[k] - lo[k]) / ld[k];
    const float tn = std::min(t1, t2), tf = std::max(t1, t2);
    if (tn > t_near) {
      t_near = tn;
      axis = k;
      sign = ld[k] > 0 ? -1.0F : 1.0F;
    }
    t_far = std::min(t_far, tf);
  }
  if (t_near > t_far || t_near < 1e-4F || !(t_near < t_max)) return false;
  hit.t = t_near;
  hit.axis = axis;
  hit.sign = sign;
  hit.local = lo + ld * t_near;
  hit.normal = p.rotation.col(axis) * sign;
  return true;
}

bool hit(const Primitive& p, const Vec3& o, const Vec3& d, float t_max, Hit& h) {
  return p.kind == Primitive::Kind::kCapsule ? hit_capsule(p, o, d, t_max, h)
                                             : hit_box(p, o, d, t_max, h);
}

// A fixed light from above, a little to the side: enough shading that shapes read in colour.
float shade(const Vec3& normal) {
  static const Vec3 light = Vec3(0.3F, 0.2F, 1.0F).normalized();
  return 0.45F + 0.55F * std::max(0.0F, normal.dot(light));
}

struct Rect {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;  // inclusive
};

// Conservative image bounds of a sphere given in camera coordinates.
Rect bounds(const Vec3& c, float r, const Intrinsics& in) {
  const Rect all{0, 0, in.width - 1, in.height - 1};
  if (c.z() - r < 0.02F) return c.z() + r < 0 ? Rect{} : all;
  auto range = [&](float x, float f, float principal, int size) {
    const float lo = std::min((x - r) / (c.z() - r), (x - r) / (c.z() + r));
    const float hi = std::max((x + r) / (c.z() - r), (x + r) / (c.z() + r));
    const int a = static_cast<int>(std::floor(f * lo + principal)) - 1;
    const int b = static_cast<int>(std::ceil(f * hi + principal)) + 1;
    return std::pair{std::max(a, 0), std::min(b, size - 1)};
  };
  const auto [u0, u1] =
      range(c.x(), static_cast<float>(in.fx), static_cast<float>(in.cx), in.width);
  const auto [v0, v1] =
      range(c.y(), static_cast<float>(in.fy), static_cast<float>(in.cy), in.height);
  return {u0, v0, u1, v1};
}

Rgb scaled(Rgb c, float s) {
  auto ch = [&](std::uint8_t x) {
    return static_cast<std::uint8_t>(std::clamp(static_cast<float>(x) * s, 0.0F, 255.0F));
  };
  return {ch(c[0]), ch(c[1]), ch(c[2])};
}

std::vector<Primitive> static_primitives(const Scenario& s) {
  std::vector<Primitive> out;
  for (std::size_t i = 0; i < s.room.boxes.size(); ++i) {
    const auto& b = s.room.boxes[i];
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(b.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    out.push_back(box(b.centre, r, b.size, b.material.colour, b.material.reflectivity,
                      static_cast<std::uint16_t>(label::kFirstBox + i)));
  }
  if (s.arm) {
    for (const auto& link : s.arm->links) {
      out.push_back(
          capsule(link, s.arm->material.colour, s.arm->material.reflectivity, label::kArm));
    }
  }
  return out;
}

std::vector<Primitive> dynamic_primitives(const Scenario& s, const DynamicScene& scene,
                                          std::vector<std::pair<Vec3, float>>& groups,
                                          std::vector<std::size_t>& group_end) {
  std::vector<Primitive> out;
  for (const auto& person : scene.people) {
    if (!person.present) continue;
    const auto spec = std::find_if(s.people.begin(), s.people.end(),
                                   [&](const Person& p) { return p.id == person.id; });
    const Rgb shirt = spec != s.people.end() ? spec->shirt : Rgb{60, 90, 170};
    const Rgb trousers = spec != s.people.end() ? spec->trousers : Rgb{50, 50, 60};
    const double refl = spec != s.people.end() ? spec->reflectivity : 0.5;
    const auto id = static_cast<std::uint16_t>(person.id);
    for (const auto& part : body_parts(person)) {
      switch (part.kind) {
        case BodyPart::Kind::kLeg:
          out.push_back(capsule(part.shape, trousers, refl, id));
          break;
        case BodyPart::Kind::kHead:
          out.push_back(capsule(part.shape, kSkin, 0.45, id));
          break;
        default:
          out.push_back(capsule(part.shape, shirt, refl, id));
          break;
      }
    }
    groups.emplace_back(Vec3(static_cast<float>(person.xy.x()), static_cast<float>(person.xy.y()),
                             static_cast<float>(person.height_m / 2)),
                        static_cast<float>(person.height_m / 2 + 0.45));
    group_end.push_back(out.size());
  }
  if (scene.robot && s.robot) {
    const auto& r = *s.robot;
    const auto& st = *scene.robot;
    const Eigen::Matrix3d rot = st.base.linear();
    const Eigen::Vector3d base_centre = st.base * Eigen::Vector3d(0, 0, r.base_size.z() / 2);
    out.push_back(box(base_centre, rot, r.base_size, r.material.colour, r.material.reflectivity,
                      label::kRobot));
    const Eigen::Vector3d cube_centre = st.marker.translation();
    const Eigen::Vector3d mast_top = cube_centre - Eigen::Vector3d(0, 0, r.marker.cube_size_m / 2);
    const Eigen::Vector3d mast_bottom = st.base * Eigen::Vector3d(0, 0, r.base_size.z());
    out.push_back(capsule({mast_bottom, mast_top, 0.025}, kMast, 0.4, label::kRobot));
    auto cube =
        box(cube_centre, st.marker.linear(), Eigen::Vector3d::Constant(r.marker.cube_size_m),
            kMarkerWhite, 0.7, label::kMarker);
    cube.marker = true;
    out.push_back(cube);
    const Eigen::Vector3d centre = (base_centre + cube_centre) / 2;
    const double radius =
        (cube_centre - base_centre).norm() / 2 + r.base_size.norm() + r.marker.cube_size_m;
    groups.emplace_back(centre.cast<float>(), static_cast<float>(radius));
    group_end.push_back(out.size());
  }
  return out;
}

// The cube's faces seen from outside: u to the right, v down, the tag upright (world up) on the
// sides and the robot's front at the top of the image on the top face. Face order as
// Marker::tag_ids: front (+x), left (+y), back (-x), right (-y), top (+z); the bottom is plain.
Rgb marker_colour(const Hit& h, const Primitive& cube,
                  const std::array<std::vector<std::uint8_t>, 5>& textures, int texture_width,
                  double tag_fraction) {
  int face = -1;
  Vec3 right, up;
  if (h.axis == 0) {
    face = h.sign > 0 ? 0 : 2;
    right = Vec3(0, h.sign, 0);
    up = Vec3::UnitZ();
  } else if (h.axis == 1) {
    face = h.sign > 0 ? 1 : 3;
    right = Vec3(-h.sign, 0, 0);
    up = Vec3::UnitZ();
  } else if (h.sign > 0) {
    face = 4;
    right = Vec3(0, -1, 0);
    up = Vec3::UnitX();
  }
  if (face < 0 || texture_width <= 2) return kMarkerWhite;
  const float half = cube.half.x();
  const float u = (h.local.dot(right) / half + 1) / 2;
  const float v = (1 - h.local.dot(up) / half) / 2;
  // libapriltag's images have one white cell around the black border.
  const int black_cells = texture_width - 2;
  const auto cell = [&](float x) {
    return static_cast<int>(std::floor((x - 0.5F) / static_cast<float>(tag_fraction) *
                                           static_cast<float>(black_cells) +
                                       static_cast<float>(black_cells) / 2)) +
           1;
  };
  const int cu = cell(u), cv = cell(v);
  if (cu < 0 || cv < 0 || cu >= texture_width || cv >= texture_width) return kMarkerWhite;
  const std::uint8_t g =
      textures[static_cast<std::size_t>(face)][static_cast<std::size_t>(cv * texture_width + cu)];
  return g > 127 ? kMarkerWhite : Rgb{20, 20, 20};
}

}  // namespace

DynamicScene dynamic_scene(const Motion& motion, double t) {
  return {motion.people(t), motion.robot(t)};
}

View::View(const Scenario& scenario, const Intrinsics& intrinsics,
           const Eigen::Isometry3d& world_T_camera, RenderOptions options)
    : intrinsics_(intrinsics), world_T_camera_(world_T_camera), options_(options) {
  const auto n =
      static_cast<std::size_t>(intrinsics.width) * static_cast<std::size_t>(intrinsics.height);
  rays_.resize(n);
  ray_z_.resize(n);
  const Eigen::Matrix3f r = world_T_camera.linear().cast<float>();
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const Vec3 cam(static_cast<float>((u - intrinsics.cx) / intrinsics.fx),
                     static_cast<float>((v - intrinsics.cy) / intrinsics.fy), 1.0F);
      const float norm = cam.norm();
      const auto i = static_cast<std::size_t>(v) * static_cast<std::size_t>(intrinsics.width) +
                     static_cast<std::size_t>(u);
      rays_[i] = r * (cam / norm);
      ray_z_[i] = 1.0F / norm;
    }
  }
  if (scenario.robot) {
    // The tag images come from libapriltag itself, so the detector decodes exactly them.
    const std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> family(tag36h11_create(),
                                                                                  tag36h11_destroy);
    for (std::size_t k = 0; k < tag_textures_.size(); ++k) {
      const std::unique_ptr<image_u8_t, void (*)(image_u8_t*)> image(
          apriltag_to_image(family.get(), scenario.robot->marker.tag_ids[k]), image_u8_destroy);
      tag_texture_width_ = image->width;
      auto& tex = tag_textures_[k];
      tex.resize(static_cast<std::size_t>(image->width * image->height));
      for (int y = 0; y < image->height; ++y) {
        for (int x = 0; x < image->width; ++x) {
          tex[static_cast<std::size_t>(y * image->width + x)] = image->buf[y * image->stride + x];
        }
      }
    }
    tag_fraction_ = scenario.robot->marker.tag_size_m / scenario.robot->marker.cube_size_m;
  }

  // The room from inside: the nearest wall, floor or ceiling each ray leaves through.
  auto& bg = background_;
  bg.width = intrinsics.width;
  bg.height = intrinsics.height;
  bg.range.assign(n, kInf);
  bg.z.assign(n, std::numeric_limits<float>::quiet_NaN());
  bg.labels.assign(n, label::kNothing);
  if (options.incidence) {
    bg.cos_incidence.assign(n, 0);
    bg.reflectivity.assign(n, 0);
  }
  if (options.colour) bg.colour.assign(n * 3, 0);
  const Vec3 o = world_T_camera.translation().cast<float>();
  const Vec3 size = scenario.room.size.cast<float>();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& d = rays_[i];
    float t = kInf;
    int axis = -1;
    float sign = 1;
    for (int k = 0; k < 3; ++k) {
      if (std::fabs(d[k]) < 1e-12F) continue;
      const float tk = d[k] > 0 ? (size[k] - o[k]) / d[k] : -o[k] / d[k];
      if (tk > 0 && tk < t) {
        t = tk;
        axis = k;
        sign = d[k] > 0 ? -1.0F : 1.0F;  // the inward normal
      }
    }
    if (axis < 0) continue;
    Vec3 normal = Vec3::Zero();
    normal[axis] = sign;
    const bool floor = axis == 2 && sign > 0;
    const auto& m = floor ? scenario.room.floor : scenario.room.walls;
    bg.range[i] = t;
    bg.z[i] = t * ray_z_[i];
    bg.labels[i] = label::kRoom;
    if (options.incidence) {
      bg.cos_incidence[i] = std::fabs(normal.dot(d));
      bg.reflectivity[i] = static_cast<float>(m.reflectivity);
    }
    if (options.colour) {
      Rgb c = scaled(m.colour, shade(normal) * (axis == 2 && sign < 0 ? 1.1F : 1.0F));
      if (floor) {
        // Floor tiles of 0.5 m: texture for the eye and for optical flow.
        const Vec3 p = o + d * t;
        const auto tile = static_cast<int>(std::floor(p.x() * 2) + std::floor(p.y() * 2));
        if (tile % 2 == 0) c = scaled(c, 0.92F);
      }
      std::copy(c.begin(), c.end(), bg.colour.begin() + static_cast<std::ptrdiff_t>(i * 3));
    }
  }
  RenderedView& target = background_;
  const auto statics = static_primitives(scenario);
  const Eigen::Isometry3f cam_T_world = world_T_camera.inverse().cast<float>();
  for (const auto& p : statics) {
    const Rect rect = bounds(cam_T_world * p.bound_centre, p.bound_radius, intrinsics);
    for (int v = rect.v0; v <= rect.v1; ++v) {
      for (int u = rect.u0; u <= rect.u1; ++u) {
        const auto i = static_cast<std::size_t>(v * intrinsics.width + u);
        Hit h;
        if (!hit(p, o, rays_[i], target.range[i], h)) continue;
        target.range[i] = h.t;
        target.z[i] = h.t * ray_z_[i];
        target.labels[i] = p.label;
        if (options.incidence) {
          target.cos_incidence[i] = std::fabs(h.normal.dot(rays_[i]));
          target.reflectivity[i] = p.reflectivity;
        }
        if (options.colour) {
          const Rgb c = scaled(p.colour, shade(h.normal));
          std::copy(c.begin(), c.end(), target.colour.begin() + static_cast<std::ptrdiff_t>(i * 3));
        }
      }
    }
  }
  // Remember the scenario's moving bodies' materials through the scenario copy in render().
  scenario_ = std::make_shared<const Scenario>(scenario);
}

void View::render(const DynamicScene& scene, RenderedView& out) const {
  out = background_;
  std::vector<std::pair<Vec3, float>> groups;
  std::vector<std::size_t> group_end;
  const auto prims = dynamic_primitives(*scenario_, scene, groups, group_end);
  const Eigen::Isometry3f cam_T_world = world_T_camera_.inverse().cast<float>();
  const Vec3 o = world_T_camera_.translation().cast<float>();
  const auto& in = intrinsics_;
  std::size_t first = 0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const Rect group_rect = bounds(cam_T_world * groups[g].first, groups[g].second, in);
    const std::size_t last = group_end[g];
    if (group_rect.u1 < group_rect.u0 || group_rect.v1 < group_rect.v0) {
      first = last;
      continue;
    }
    for (std::size_t k = first; k < last; ++k) {
      const auto& p = prims[k];
      Rect r = bounds(cam_T_world * p.bound_centre, p.bound_radius, in);
      r = {std::max(r.u0, group_rect.u0), std::max(r.v0, group_rect.v0),
           std::min(r.u1, group_rect.u1), std::min(r.v1, group_rect.v1)};
      for (int v = r.v0; v <= r.v1; ++v) {
        for (int u = r.u0; u <= r.u1; ++u) {
          const auto i = static_cast<std::size_t>(v * in.width + u);
          Hit h;
          if (!hit(p, o, rays_[i], out.range[i], h)) continue;
          out.range[i] = h.t;
          out.z[i] = h.t * ray_z_[i];
          out.labels[i] = p.label;
          if (options_.incidence) {
            out.cos_incidence[i] = std::fabs(h.normal.dot(rays_[i]));
            out.reflectivity[i] = p.reflectivity;
          }
          if (!options_.colour) continue;
          Rgb albedo = p.colour;
          if (p.marker)
            albedo = marker_colour(h, p, tag_textures_, tag_texture_width_, tag_fraction_);
          const Rgb c = scaled(albedo, shade(h.normal));
          std::copy(c.begin(), c.end(), out.colour.begin() + static_cast<std::ptrdiff_t>(i * 3));
        }
      }
    }
    first = last;
  }
}

Eigen::Vector3d View::point(int u, int v, double range) const {
  const auto i = static_cast<std::size_t>(v * intrinsics_.width + u);
  return world_T_camera_.translation() + rays_[i].cast<double>() * range;
}

std::optional<Eigen::Vector2d> View::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d c = world_T_camera_.inverse() * world;
  if (c.z() <= 1e-6) return std::nullopt;
  return Eigen::Vector2d(intrinsics_.fx * c.x() / c.z() + intrinsics_.cx,
                         intrinsics_.fy * c.y() / c.z() + intrinsics_.cy);
}

}  // namespace ptg::sim
