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
constexpr int kBlock = 8;

// Row-major index of (u, v), computed in size_t so that large images cannot overflow int.
inline std::size_t at(int u, int v, int width) {
  return static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
         static_cast<std::size_t>(u);
}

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
  // Capsules, for one camera origin o (prepare()): what every ray's test would recompute.
  Vec3 mid_from_o = Vec3::Zero();  // (a + b) / 2 - o
  Vec3 o_from_a = Vec3::Zero();    // o - a
  Vec3 ab = Vec3::Zero();
  float ab2 = 0;
  Vec3 bound_from_o = Vec3::Zero();  // bound_centre - o
  float bound_from_o2 = 0;
  float bound_r = 0;  // bound_radius, a little larger: a conservative test
  float bound_r2 = 0;
  // Boxes, for the same origin: the origin in the box frame, and box_R_world.
  Vec3 o_in_box = Vec3::Zero();
  Eigen::Matrix3f box_R_world = Eigen::Matrix3f::Identity();
};

void prepare(Primitive& p, const Vec3& o) {
  p.ab = p.b - p.a;
  p.ab2 = p.ab.squaredNorm();
  p.mid_from_o = (p.a + p.b) * 0.5F - o;
  p.o_from_a = o - p.a;
  p.bound_from_o = p.bound_centre - o;
  p.bound_from_o2 = p.bound_from_o.squaredNorm();
  p.bound_r = p.bound_radius * 1.001F + 1e-4F;
  p.bound_r2 = p.bound_r * p.bound_r;
  p.box_R_world = p.rotation.transpose();
  p.o_in_box = p.box_R_world * (o - p.centre);
}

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
// is o + t d with |d| = 1; the capsule is the set of points within r of segment ab. In float,
// from a ray origin moved next to the capsule first: the quadratic's terms then stay near the
// capsule's size instead of the camera distance, and the silhouette does not cancel away.
[[gnu::always_inline]] inline bool hit_capsule(const Primitive& p, const Vec3& d, float t_max,
                                               bool want_normal, Hit& hit) {
  const float t0 = p.mid_from_o.dot(d);
  const Vec3 ao = p.o_from_a + d * t0;  // `near` - a, `near` being o + t0 d
  const float r2 = p.radius * p.radius;
  auto sphere = [&](const Vec3& near_from_c) {
    const float q = near_from_c.dot(d);
    const float h = q * q - (near_from_c.squaredNorm() - r2);
    if (h < 0) return kInf;
    return -q - std::sqrt(h);
  };
  float t = kInf;   // relative to `near`
  float along = 0;  // where on ab the hit's axis point is, times |ab|
  if (p.ab2 > 1e-10F) {
    // Infinite cylinder around ab, then clip to the segment; the caps are spheres at a and b.
    const float ab_d = p.ab.dot(d), ab_ao = p.ab.dot(ao);
    const float qa = p.ab2 - ab_d * ab_d;
    const float qb = p.ab2 * ao.dot(d) - ab_ao * ab_d;
    const float qc = p.ab2 * ao.squaredNorm() - ab_ao * ab_ao - r2 * p.ab2;
    const float h = qb * qb - qa * qc;
    // Missing the infinite cylinder misses the caps too: they lie inside it.
    if (qa > 1e-10F && h < 0) return false;
    if (qa > 1e-10F) {
      const float tc = (-qb - std::sqrt(h)) / qa;
      along = ab_ao + tc * ab_d;
      if (along > 0 && along < p.ab2) t = tc;
    }
    if (t == kInf) {
      const float ta = sphere(ao), tb = sphere(ao - p.ab);
      t = std::min(ta, tb);
      along = ta < tb ? 0 : p.ab2;
    }
  } else {
    t = sphere(ao);
  }
  const float total = t0 + t;
  if (t == kInf || !(total > 1e-4F) || !(total < t_max)) return false;
  hit.t = total;
  if (want_normal) {
    const Vec3 axis_point_from_a = p.ab2 > 1e-10F ? Vec3(p.ab * (along / p.ab2)) : Vec3::Zero();
    hit.normal = (ao + d * t - axis_point_from_a).normalized();
  }
  return true;
}

bool hit_box(const Primitive& p, const Vec3& d, float t_max, Hit& hit) {
  const Vec3& lo = p.o_in_box;
  const Vec3 ld = p.box_R_world * d;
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

bool hit(const Primitive& p, const Vec3& d, float t_max, Hit& h, bool want_normal = true) {
  // Most rays of a bounding rectangle miss: the bounding sphere, in float, rejects them.
  const float along = p.bound_from_o.dot(d);
  if (p.bound_from_o2 - along * along > p.bound_r2) return false;
  if (along + p.bound_r < 0 || along - p.bound_r > t_max) return false;
  return p.kind == Primitive::Kind::kCapsule ? hit_capsule(p, d, t_max, want_normal, h)
                                             : hit_box(p, d, t_max, h);
}

// What a pixel keeps of the nearest hit so far (colour views shade it too).
void keep(RenderedView& out, std::size_t i, const Hit& h, const Primitive& p, float ray_z,
          const Vec3& ray, bool incidence) {
  out.range[i] = h.t;
  out.z[i] = h.t * ray_z;
  out.labels[i] = p.label;
  if (incidence) {
    out.cos_incidence[i] = std::fabs(h.normal.dot(ray));
    out.reflectivity[i] = p.reflectivity;
  }
}

// A fixed light from above, a little to the side: enough shading that shapes read in colour.
// The direction is a function's static, not a namespace one, so that a View made during static
// initialisation finds it made; the render loop fetches it once, so that shade() inlines.
const Vec3& light_direction() {
  static const Vec3 light = Vec3(0.3F, 0.2F, 1.0F).normalized();
  return light;
}
float shade(const Vec3& normal, const Vec3& light = light_direction()) {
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

// Could any ray of a cone (apex o, unit axis w, half-angle tangent tan_half) reach the part?
// Conservative: the cone, up to the part's farthest point T, lies within T * tan_half of its axis;
// the part lies within its radius of its axis segment (a point, for boxes' bounding spheres).
bool cone_may_hit(const Primitive& p, const Vec3& o, const Vec3& w, float tan_half) {
  const Vec3 a = p.kind == Primitive::Kind::kCapsule ? p.a : p.bound_centre;
  const Vec3 b = p.kind == Primitive::Kind::kCapsule ? p.b : p.bound_centre;
  const float radius = p.kind == Primitive::Kind::kCapsule ? p.radius : p.bound_radius;
  const float far = std::max((a - o).norm(), (b - o).norm()) + radius;
  // Closest points of segment ab and the axis segment o + s w, s in [0, far].
  const Vec3 d1 = b - a, d2 = w * far, r = a - o;
  const float aa = d1.squaredNorm(), ee = d2.squaredNorm(), ff = d2.dot(r);
  float s = 0, t = 0;
  if (aa <= 1e-12F) {
    t = std::clamp(ff / ee, 0.0F, 1.0F);
  } else {
    const float c = d1.dot(r), bb = d1.dot(d2);
    const float denom = aa * ee - bb * bb;
    s = denom > 1e-12F ? std::clamp((bb * ff - c * ee) / denom, 0.0F, 1.0F) : 0.0F;
    t = (bb * s + ff) / ee;
    if (t < 0) {
      t = 0;
      s = std::clamp(-c / aa, 0.0F, 1.0F);
    } else if (t > 1) {
      t = 1;
      s = std::clamp((bb - c) / aa, 0.0F, 1.0F);
    }
  }
  const float gap = ((a + d1 * s) - (o + d2 * t)).norm();
  return gap <= radius + far * tan_half;
}

// A capsule is a sphere swept along its axis: its image lies within the union of its two end
// spheres' rectangles, far tighter than one sphere around the whole limb.
Rect primitive_bounds(const Primitive& p, const Eigen::Isometry3f& cam_T_world,
                      const Intrinsics& in) {
  if (p.kind != Primitive::Kind::kCapsule) {
    return bounds(cam_T_world * p.bound_centre, p.bound_radius, in);
  }
  const Rect a = bounds(cam_T_world * p.a, p.radius, in);
  const Rect b = bounds(cam_T_world * p.b, p.radius, in);
  const bool a_empty = a.u1 < a.u0 || a.v1 < a.v0, b_empty = b.u1 < b.u0 || b.v1 < b.v0;
  if (a_empty || b_empty) {
    // One end behind the camera or off the image: the swept hull may still cross the image.
    return bounds(cam_T_world * p.bound_centre, p.bound_radius, in);
  }
  return {std::min(a.u0, b.u0), std::min(a.v0, b.v0), std::max(a.u1, b.u1), std::max(a.v1, b.v1)};
}

Rgb scaled(Rgb c, float s) {
  auto ch = [&](std::uint8_t x) {
    return static_cast<std::uint8_t>(std::clamp(static_cast<float>(x) * s, 0.0F, 255.0F));
  };
  return {ch(c[0]), ch(c[1]), ch(c[2])};
}

// scaled(c, shade(normal, light)) for the moving bodies, once per pixel they win. shade() lies in
// 0.45..1 (a little over 1 at most, from rounding), so every product lies in 0..255.x and the
// truncating conversion gives the bytes scaled()'s clamp gives, without its branches.
Rgb shaded(Rgb c, const Vec3& normal, const Vec3& light) {
  const float s = shade(normal, light);
  auto ch = [&](std::uint8_t x) {
    return static_cast<std::uint8_t>(static_cast<int>(static_cast<float>(x) * s));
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
  const std::uint8_t g = textures[static_cast<std::size_t>(face)][at(cu, cv, texture_width)];
  return g > 127 ? kMarkerWhite : Rgb{20, 20, 20};
}

}  // namespace

DynamicScene dynamic_scene(const Motion& motion, double t) {
  return {motion.people(t), motion.robot(t)};
}

View::View(const Scenario& scenario, const Intrinsics& intrinsics,
           const Eigen::Isometry3d& world_T_camera, RenderOptions options)
    : intrinsics_(intrinsics),
      world_T_camera_(world_T_camera),
      options_(options),
      scenario_(std::make_shared<const Scenario>(scenario)) {
  const auto n =
      static_cast<std::size_t>(intrinsics.width) * static_cast<std::size_t>(intrinsics.height);
  ray_z_.resize(n);
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const Vec3 cam(static_cast<float>((u - intrinsics.cx) / intrinsics.fx),
                     static_cast<float>((v - intrinsics.cy) / intrinsics.fy), 1.0F);
      ray_z_[at(u, v, intrinsics.width)] = 1.0F / cam.norm();
    }
  }
  blocks_x_ = (intrinsics.width + kBlock - 1) / kBlock;
  const int blocks_y = (intrinsics.height + kBlock - 1) / kBlock;
  for (int by = 0; by < blocks_y; ++by) {
    for (int bx = 0; bx < blocks_x_; ++bx) {
      const int u0 = bx * kBlock, v0 = by * kBlock;
      const int u1 = std::min(u0 + kBlock, intrinsics.width) - 1;
      const int v1 = std::min(v0 + kBlock, intrinsics.height) - 1;
      const auto ray = [&](double u, double v) {
        return Eigen::Vector3d((u - intrinsics.cx) / intrinsics.fx,
                               (v - intrinsics.cy) / intrinsics.fy, 1)
            .normalized();
      };
      const Eigen::Vector3d axis = ray((u0 + u1) / 2.0, (v0 + v1) / 2.0);
      double widest = 0;  // the corner rays, half a pixel out, bound every ray of the block
      for (const double u : {u0 - 0.5, u1 + 0.5}) {
        for (const double v : {v0 - 0.5, v1 + 0.5}) {
          widest = std::max(widest, std::acos(std::clamp(axis.dot(ray(u, v)), -1.0, 1.0)));
        }
      }
      block_axes_.push_back(axis);
      block_tan_.push_back(static_cast<float>(std::tan(widest) * 1.01 + 1e-4));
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
      tex.resize(at(0, image->height, image->width));
      for (int y = 0; y < image->height; ++y) {
        for (int x = 0; x < image->width; ++x) {
          tex[at(x, y, image->width)] = image->buf[y * image->stride + x];
        }
      }
    }
    tag_fraction_ = scenario.robot->marker.tag_size_m / scenario.robot->marker.cube_size_m;
  }
  cast_static();
}

void View::move_to(const Eigen::Isometry3d& world_T_camera) {
  // The first call always casts again, from the camera-frame rays: every frame of a moving view
  // then comes from the same arithmetic, whichever pose it was made at first.
  if (!camera_rays_.empty() && world_T_camera.matrix() == world_T_camera_.matrix()) return;
  if (camera_rays_.empty()) {
    camera_rays_.resize(rays_.size());
    for (int v = 0; v < intrinsics_.height; ++v) {
      for (int u = 0; u < intrinsics_.width; ++u) {
        const Vec3 cam(static_cast<float>((u - intrinsics_.cx) / intrinsics_.fx),
                       static_cast<float>((v - intrinsics_.cy) / intrinsics_.fy), 1.0F);
        camera_rays_[at(u, v, intrinsics_.width)] = cam / cam.norm();
      }
    }
  }
  world_T_camera_ = world_T_camera;
  cast_static();
  // Renders into views made from the old cache must start again from the new one.
  identity_ = std::make_shared<const int>(0);
}

void View::cast_static() {
  const auto& intrinsics = intrinsics_;
  const auto& world_T_camera = world_T_camera_;
  const auto& scenario = *scenario_;
  const auto options = options_;
  const auto n =
      static_cast<std::size_t>(intrinsics.width) * static_cast<std::size_t>(intrinsics.height);
  rays_.resize(n);
  const Eigen::Matrix3f r = world_T_camera.linear().cast<float>();
  if (!camera_rays_.empty()) {
    for (std::size_t i = 0; i < n; ++i) rays_[i] = r * camera_rays_[i];
  } else {
    for (int v = 0; v < intrinsics.height; ++v) {
      for (int u = 0; u < intrinsics.width; ++u) {
        const Vec3 cam(static_cast<float>((u - intrinsics.cx) / intrinsics.fx),
                       static_cast<float>((v - intrinsics.cy) / intrinsics.fy), 1.0F);
        rays_[at(u, v, intrinsics.width)] = r * (cam / cam.norm());
      }
    }
  }
  block_rays_.resize(block_axes_.size());
  for (std::size_t b = 0; b < block_axes_.size(); ++b) {
    block_rays_[b] = (world_T_camera.linear() * block_axes_[b]).cast<float>();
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
  auto statics = static_primitives(scenario);
  for (auto& p : statics) prepare(p, o);
  const Eigen::Isometry3f cam_T_world = world_T_camera.inverse().cast<float>();
  for (const auto& p : statics) {
    const Rect rect = bounds(cam_T_world * p.bound_centre, p.bound_radius, intrinsics);
    for (int v = rect.v0; v <= rect.v1; ++v) {
      for (int u = rect.u0; u <= rect.u1; ++u) {
        const auto i = at(u, v, intrinsics.width);
        Hit h;
        if (!hit(p, rays_[i], target.range[i], h)) continue;
        keep(target, i, h, p, ray_z_[i], rays_[i], options.incidence);
        if (options.colour) {
          const Rgb c = scaled(p.colour, shade(h.normal));
          std::copy(c.begin(), c.end(), target.colour.begin() + static_cast<std::ptrdiff_t>(i * 3));
        }
      }
    }
  }
}

void View::render(const DynamicScene& scene, RenderedView& out) const {
  if (out.rendered_by.lock() != identity_) {
    out = background_;
    out.rendered_by = identity_;
  } else {
    // Only what moving bodies covered last time differs from the static room.
    const auto w = static_cast<std::size_t>(background_.width);
    auto restore = [&](auto& to, const auto& from, std::size_t channels) {
      if (from.empty()) return;
      for (const auto& r : out.dirty) {
        for (int v = r[1]; v <= r[3]; ++v) {
          const std::size_t begin =
              (static_cast<std::size_t>(v) * w + static_cast<std::size_t>(r[0])) * channels;
          const std::size_t count = static_cast<std::size_t>(r[2] - r[0] + 1) * channels;
          std::copy_n(from.begin() + static_cast<std::ptrdiff_t>(begin), count,
                      to.begin() + static_cast<std::ptrdiff_t>(begin));
        }
      }
    };
    restore(out.range, background_.range, 1);
    restore(out.z, background_.z, 1);
    restore(out.labels, background_.labels, 1);
    restore(out.cos_incidence, background_.cos_incidence, 1);
    restore(out.reflectivity, background_.reflectivity, 1);
    restore(out.colour, background_.colour, 3);
  }
  out.dirty.clear();
  std::vector<std::pair<Vec3, float>> groups;
  std::vector<std::size_t> group_end;
  auto prims = dynamic_primitives(*scenario_, scene, groups, group_end);
  const Eigen::Isometry3f cam_T_world = world_T_camera_.inverse().cast<float>();
  const Vec3 o = world_T_camera_.translation().cast<float>();
  for (auto& p : prims) prepare(p, o);
  const auto& in = intrinsics_;
  // Nearest first: a pixel already hit rejects what lies behind in the cheap sphere test.
  const auto nearer = [&](const Primitive& a, const Primitive& b) {
    return (a.bound_centre - o).squaredNorm() < (b.bound_centre - o).squaredNorm();
  };
  std::vector<std::size_t> order(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    order[g] = g;
    std::sort(prims.begin() + static_cast<std::ptrdiff_t>(g == 0 ? 0 : group_end[g - 1]),
              prims.begin() + static_cast<std::ptrdiff_t>(group_end[g]), nearer);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return (groups[a].first - o).squaredNorm() < (groups[b].first - o).squaredNorm();
  });
  const bool colour = options_.colour;
  // Colour is shaded whenever a part wins a pixel, with the normal its test computes anyway. The
  // bodies are cast nearest first, so few pixels are won twice (1 in 20 in ptg_bench_sim's
  // FullHD frames), and testing the final winner again to shade it cost as much as its first test.
  const bool want_normal = options_.incidence || colour;
  const Vec3& light = light_direction();
  for (const std::size_t g : order) {
    const std::size_t first = g == 0 ? 0 : group_end[g - 1];
    const Rect group_rect = bounds(cam_T_world * groups[g].first, groups[g].second, in);
    const std::size_t last = group_end[g];
    if (group_rect.u1 < group_rect.u0 || group_rect.v1 < group_rect.v0) continue;
    // One dirty rectangle per body, not per part: the parts' rectangles overlap, and per-part
    // rectangles would restore each pixel of the overlaps once per part.
    Rect drawn{in.width, in.height, -1, -1};
    Hit h;  // one for the body's rays: zeroing a fresh one per ray showed in the profile
    for (std::size_t k = first; k < last; ++k) {
      const auto& p = prims[k];
      Rect r = primitive_bounds(p, cam_T_world, in);
      r = {std::max(r.u0, group_rect.u0), std::max(r.v0, group_rect.v0),
           std::min(r.u1, group_rect.u1), std::min(r.v1, group_rect.v1)};
      if (r.u1 < r.u0 || r.v1 < r.v0) continue;
      drawn = {std::min(drawn.u0, r.u0), std::min(drawn.v0, r.v0), std::max(drawn.u1, r.u1),
               std::max(drawn.v1, r.v1)};
      for (int bv = r.v0 / kBlock; bv <= r.v1 / kBlock; ++bv) {
        for (int bu = r.u0 / kBlock; bu <= r.u1 / kBlock; ++bu) {
          const auto block = at(bu, bv, blocks_x_);
          if (!cone_may_hit(p, o, block_rays_[block], block_tan_[block])) continue;
          const int v_end = std::min(r.v1, bv * kBlock + kBlock - 1);
          const int u_end = std::min(r.u1, bu * kBlock + kBlock - 1);
          for (int v = std::max(r.v0, bv * kBlock); v <= v_end; ++v) {
            for (int u = std::max(r.u0, bu * kBlock); u <= u_end; ++u) {
              const auto i = at(u, v, in.width);
              if (!hit(p, rays_[i], out.range[i], h, want_normal)) continue;
              keep(out, i, h, p, ray_z_[i], rays_[i], options_.incidence);
              if (!colour) continue;
              const Rgb albedo =
                  p.marker ? marker_colour(h, p, tag_textures_, tag_texture_width_, tag_fraction_)
                           : p.colour;
              const Rgb c = shaded(albedo, h.normal, light);
              std::copy(c.begin(), c.end(),
                        out.colour.begin() + static_cast<std::ptrdiff_t>(i * 3));
            }
          }
        }
      }
    }
    if (drawn.u1 >= drawn.u0) out.dirty.push_back({drawn.u0, drawn.v0, drawn.u1, drawn.v1});
  }
}

Eigen::Vector3d View::point(int u, int v, double range) const {
  const auto i = at(u, v, intrinsics_.width);
  return world_T_camera_.translation() + rays_[i].cast<double>() * range;
}

std::optional<Eigen::Vector2d> View::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d c = world_T_camera_.inverse() * world;
  if (c.z() <= 1e-6) return std::nullopt;
  return Eigen::Vector2d(intrinsics_.fx * c.x() / c.z() + intrinsics_.cx,
                         intrinsics_.fy * c.y() / c.z() + intrinsics_.cy);
}

}  // namespace ptg::sim
