#include "sequences/render.hpp"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace vti::sequences {

namespace {
constexpr double kNear = 0.05, kFar = 160.0, kGroundFar = 400.0;
constexpr double kEps = 1e-9;

bool intersect_ground(const Vec3& o, const Vec3& d, double ground, Hit* hit) {
  if (d.z() >= -kEps) return false;
  const double t = (ground - o.z()) / d.z();
  if (t <= kNear || t >= hit->t || t > kGroundFar) return false;
  hit->t = t;
  hit->prim = -1;
  hit->face = 4;
  hit->p = o + t * d;
  hit->n = Vec3::UnitZ();
  hit->u = hit->p.x(), hit->v = hit->p.y();
  hit->q = hit->p;
  return true;
}
}  // namespace

bool intersect(const Primitive& p, const Vec3& o, const Vec3& d, double t_min, Hit* hit) {
  if (p.type == Primitive::Type::kBox) {
    // Ray in the box frame (yaw about z).
    const Vec3 r = o - p.center;
    const Vec3 ol(p.cos_yaw * r.x() + p.sin_yaw * r.y(), -p.sin_yaw * r.x() + p.cos_yaw * r.y(), r.z());
    const Vec3 dl(p.cos_yaw * d.x() + p.sin_yaw * d.y(), -p.sin_yaw * d.x() + p.cos_yaw * d.y(), d.z());
    double t0 = -1e30, t1 = 1e30;
    int axis = -1;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(dl[a]) < kEps) {
        if (std::abs(ol[a]) > p.half[a]) return false;
        continue;
      }
      const double inv = 1.0 / dl[a];
      double ta = (-p.half[a] - ol[a]) * inv, tb = (p.half[a] - ol[a]) * inv;
      if (ta > tb) std::swap(ta, tb);
      if (ta > t0) t0 = ta, axis = a;
      t1 = std::min(t1, tb);
      if (t0 > t1) return false;
    }
    if (axis < 0 || t0 <= t_min || t0 >= hit->t) return false;  // inside the box or farther than the best
    const double sign = dl[axis] > 0 ? -1.0 : 1.0;
    Vec3 nl = Vec3::Zero();
    nl[axis] = sign;
    hit->t = t0;
    hit->face = 2 * axis + (sign > 0 ? 0 : 1);
    hit->q = ol + t0 * dl;
    hit->p = o + t0 * d;
    hit->n = Vec3(p.cos_yaw * nl.x() - p.sin_yaw * nl.y(), p.sin_yaw * nl.x() + p.cos_yaw * nl.y(), nl.z());
    const Vec3 c = hit->q + p.half;  // corner-based face coordinates in metres
    if (axis == 0) hit->u = c.y(), hit->v = c.z();
    else if (axis == 1) hit->u = c.x(), hit->v = c.z();
    else hit->u = c.x(), hit->v = c.y();
    return true;
  }
  // Vertical cylinder: side, then top cap.
  const double r = p.half.x(), z0 = p.center.z() - p.half.z(), z1 = p.center.z() + p.half.z();
  const double ox = o.x() - p.center.x(), oy = o.y() - p.center.y();
  const double a = d.x() * d.x() + d.y() * d.y();
  bool found = false;
  if (a > kEps) {
    const double b = ox * d.x() + oy * d.y();
    const double c = ox * ox + oy * oy - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const double z = o.z() + t * d.z();
      if (t > t_min && t < hit->t && z >= z0 && z <= z1) {
        hit->t = t;
        hit->p = o + t * d;
        hit->n = Vec3(hit->p.x() - p.center.x(), hit->p.y() - p.center.y(), 0) / r;
        hit->face = 2;
        hit->u = r * (std::atan2(hit->n.y(), hit->n.x()) + M_PI);
        hit->v = z - z0;
        hit->q = hit->p - p.center;
        found = true;
      }
    }
  }
  if (std::abs(d.z()) > kEps) {
    const double zc = d.z() < 0 ? z1 : z0;
    const double t = (zc - o.z()) / d.z();
    if (t > t_min && t < hit->t) {
      const double x = ox + t * d.x(), y = oy + t * d.y();
      if (x * x + y * y <= r * r) {
        hit->t = t;
        hit->p = o + t * d;
        hit->n = Vec3(0, 0, d.z() < 0 ? 1 : -1);
        hit->face = d.z() < 0 ? 4 : 5;
        hit->u = x, hit->v = y;
        hit->q = hit->p - p.center;
        found = true;
      }
    }
  }
  return found;
}

struct CameraRenderer::FrameBins {
  std::vector<std::vector<int>> tiles;  // primitive indices per tile, nearest zmin first
  std::vector<float> zmin;              // per primitive (camera Z of its nearest corner)
};

CameraRenderer::CameraRenderer(const CameraCalibration& cam)
    : cam_(cam), thermal_(cam.modality == Modality::kThermal), w_(cam.model.width), h_(cam.model.height) {
  require(w_ > 0 && h_ > 0, "camera " + cam.label + " has no resolution");
  tiles_x_ = (w_ + kTile - 1) / kTile;
  tiles_y_ = (h_ + kTile - 1) / kTile;
  // One pixel of margin around the image so that bilinear lookups at the border stay inside.
  rx_.resize(static_cast<size_t>(w_ + 2) * (h_ + 2));
  ry_.resize(rx_.size());
  for (int v = -1; v <= h_; ++v)
    for (int u = -1; u <= w_; ++u) {
      Vec3 ray;
      if (!cam.model.unproject(Vec2(u, v), &ray)) throw Error("unproject failed for camera " + cam.label);
      const size_t i = static_cast<size_t>(v + 1) * (w_ + 2) + (u + 1);
      rx_[i] = static_cast<float>(ray.x() / ray.z());
      ry_[i] = static_cast<float>(ray.y() / ray.z());
    }
  tile_rect_.resize(static_cast<size_t>(tiles_x_) * tiles_y_);
  for (int ty = 0; ty < tiles_y_; ++ty)
    for (int tx = 0; tx < tiles_x_; ++tx) {
      Eigen::Vector4f r(1e9f, -1e9f, 1e9f, -1e9f);
      // Include the sub-pixel sample positions (half a pixel beyond the tile).
      for (int v = ty * kTile - 1; v <= std::min(h_, (ty + 1) * kTile); ++v)
        for (int u = tx * kTile - 1; u <= std::min(w_, (tx + 1) * kTile); ++u) {
          const size_t i = static_cast<size_t>(v + 1) * (w_ + 2) + (u + 1);
          r[0] = std::min(r[0], rx_[i]), r[1] = std::max(r[1], rx_[i]);
          r[2] = std::min(r[2], ry_[i]), r[3] = std::max(r[3], ry_[i]);
        }
      tile_rect_[static_cast<size_t>(ty) * tiles_x_ + tx] = r;
      image_rect_[0] = std::min(image_rect_[0], r[0]), image_rect_[1] = std::max(image_rect_[1], r[1]);
      image_rect_[2] = std::min(image_rect_[2], r[2]), image_rect_[3] = std::max(image_rect_[3], r[3]);
    }
}

Vec2 CameraRenderer::ray_at(double u, double v) const {
  u = std::clamp(u, -1.0, static_cast<double>(w_)), v = std::clamp(v, -1.0, static_cast<double>(h_));
  const int u0 = std::min(static_cast<int>(std::floor(u)), w_ - 1), v0 = std::min(static_cast<int>(std::floor(v)), h_ - 1);
  const double fu = u - u0, fv = v - v0;
  const size_t stride = static_cast<size_t>(w_ + 2);
  const size_t i = static_cast<size_t>(v0 + 1) * stride + (u0 + 1);
  auto lerp = [&](const std::vector<float>& t) {
    return (1 - fv) * ((1 - fu) * t[i] + fu * t[i + 1]) + fv * ((1 - fu) * t[i + stride] + fu * t[i + stride + 1]);
  };
  return Vec2(lerp(rx_), lerp(ry_));
}

void CameraRenderer::bin(const Scene& scene, const SE3& T_w_c, FrameBins* bins) const {
  const SE3 T_c_w = T_w_c.inverse();
  const Mat3 R = T_c_w.rotation();
  const Vec3 t = T_c_w.translation();
  bins->tiles.assign(tile_rect_.size(), {});
  bins->zmin.assign(scene.primitives.size(), 0.f);
  std::vector<std::pair<float, int>> order;
  std::vector<Eigen::Vector4d> bounds(scene.primitives.size());
  for (size_t k = 0; k < scene.primitives.size(); ++k) {
    const auto& p = scene.primitives[k];
    double zmin = 1e30, zmax = -1e30;
    Vec3 pc[8];
    for (int i = 0; i < 8; ++i) {
      pc[i] = R * p.corners[i] + t;
      zmin = std::min(zmin, pc[i].z()), zmax = std::max(zmax, pc[i].z());
    }
    if (zmax < kNear || zmin > kFar) continue;
    // Bounds in normalised coordinates of the part in front of the near plane: the corners in
    // front plus the points where the box edges cross the plane (the clipped box is their hull).
    double xmin = 1e30, xmax = -1e30, ymin = 1e30, ymax = -1e30;
    auto add = [&](const Vec3& c) {
      const double x = c.x() / c.z(), y = c.y() / c.z();
      xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    };
    for (int i = 0; i < 8; ++i) {
      if (pc[i].z() >= kNear) add(pc[i]);
      for (int bit : {1, 2, 4}) {
        const int j = i | bit;
        if (j == i) continue;
        const double za = pc[i].z() - kNear, zb = pc[j].z() - kNear;
        if ((za < 0) != (zb < 0)) {
          const double f = za / (za - zb);
          Vec3 c = pc[i] + f * (pc[j] - pc[i]);
          c.z() = kNear;
          add(c);
        }
      }
    }
    if (xmax < image_rect_[0] || xmin > image_rect_[1] || ymax < image_rect_[2] || ymin > image_rect_[3]) continue;
    bins->zmin[k] = static_cast<float>(std::max(kNear, zmin));
    bounds[k] = Eigen::Vector4d(xmin, xmax, ymin, ymax);
    order.emplace_back(bins->zmin[k], static_cast<int>(k));
  }
  std::sort(order.begin(), order.end());
  for (const auto& [z, k] : order) {
    const auto& b = bounds[k];
    for (size_t ti = 0; ti < tile_rect_.size(); ++ti) {
      const auto& r = tile_rect_[ti];
      if (b[1] < r[0] || b[0] > r[1] || b[3] < r[2] || b[2] > r[3]) continue;
      bins->tiles[ti].push_back(k);
    }
  }
}

bool CameraRenderer::trace_brute(const Scene& scene, const Vec3& o, const Vec3& d, Hit* hit) {
  hit->t = 1e30;
  hit->prim = -2;
  intersect_ground(o, d, scene.ground_height, hit);
  for (size_t k = 0; k < scene.primitives.size(); ++k)
    if (intersect(scene.primitives[k], o, d, kNear, hit)) hit->prim = static_cast<int>(k);
  return hit->prim != -2;
}

void CameraRenderer::render(const Scene& scene, const LightingContext& lighting, const SE3& T_w_c, bool supersample,
                            RenderOutput* out) const {
  FrameBins bins;
  bin(scene, T_w_c, &bins);
  const Mat3 R = T_w_c.rotation();
  const Vec3 o = T_w_c.translation();
  const double focal = 0.5 * (cam_.model.fx + cam_.model.fy);
  out->radiance.create(h_, w_, thermal_ ? CV_32FC1 : CV_32FC3);
  out->depth.create(h_, w_, CV_32F);
  out->prim.create(h_, w_, CV_32S);
  const Radiometry radiometry;

  // One sample: nearest hit along camera ray (x, y, 1) and its shaded value.
  auto sample = [&](double x, double y, int tile, Hit* hit, Vec3* rgb, double* tir) {
    const Vec3 d = R * Vec3(x, y, 1.0);
    hit->t = 1e30;
    hit->prim = -2;
    intersect_ground(o, d, scene.ground_height, hit);
    for (int k : bins.tiles[tile]) {
      if (bins.zmin[k] >= hit->t) break;  // every later primitive is farther than the best hit
      if (intersect(scene.primitives[k], o, d, kNear, hit)) hit->prim = k;
    }
    const Vec3 dn = d.normalized();
    if (hit->prim == -2) {
      if (thermal_) *tir = radiometry.signal(sky_temperature(scene, dn));
      else *rgb = sky_rgb(scene, dn);
      return;
    }
    // Pixel footprint on the surface, widened at grazing angles (texture prefilter width).
    const double cosi = std::max(0.15, std::abs(hit->n.dot(dn)));
    const double fp = hit->t / focal / cosi;
    if (thermal_) {
      const ThermalSample ts = shade_thermal(lighting, *hit, fp);
      *tir = ts.emissivity * radiometry.signal(ts.temperature_k) + (1 - ts.emissivity) * radiometry.signal(ts.reflected_k);
    } else {
      *rgb = shade_rgb(lighting, *hit, dn, fp);
    }
  };

  // Which surface a pixel centre sees, for the supersampling decision below: primitive and face
  // (a box's faces meet at a geometric edge), with continuous surfaces built from chunks (road,
  // pavements, floors, walls, ceilings) counted as one surface: their chunk seams are not edges.
  auto surface_key = [&](const Hit& hit) -> int64_t {
    if (hit.prim < 0) return hit.prim;
    const Material m = scene.primitives[hit.prim].material;
    const bool chunked = m == Material::kAsphalt || m == Material::kPavement || m == Material::kConcreteFloor ||
                         m == Material::kCeiling || m == Material::kWall || m == Material::kPlainWall ||
                         m == Material::kMarking;
    return 8 * (chunked ? 1000000 + static_cast<int64_t>(m) : static_cast<int64_t>(hit.prim)) + hit.face;
  };
  const bool edge_keys = !thermal_ && supersample;  // only the supersampling pass reads them
  std::vector<int64_t> edge_key(edge_keys ? static_cast<size_t>(w_) * h_ : 0);
  cv::parallel_for_(cv::Range(0, h_), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      float* depth = out->depth.ptr<float>(v);
      int* prim = out->prim.ptr<int>(v);
      for (int u = 0; u < w_; ++u) {
        const size_t i = static_cast<size_t>(v + 1) * (w_ + 2) + (u + 1);
        const int tile = (v / kTile) * tiles_x_ + (u / kTile);
        Hit hit;
        Vec3 rgb;
        double tir = 0;
        sample(rx_[i], ry_[i], tile, &hit, &rgb, &tir);
        depth[u] = hit.prim == -2 ? 0.f : static_cast<float>(hit.t);
        prim[u] = hit.prim;
        if (edge_keys) edge_key[static_cast<size_t>(v) * w_ + u] = surface_key(hit);
        if (thermal_) out->radiance.ptr<float>(v)[u] = static_cast<float>(tir);
        else out->radiance.ptr<cv::Vec3f>(v)[u] = cv::Vec3f(rgb.x(), rgb.y(), rgb.z());
      }
    }
  });

  out->supersampled_pixels = 0;
  if (thermal_ || !supersample) return;
  // Adaptive 2x2 supersampling at geometric edges: where a neighbour's centre sample sees another
  // surface (or face), or where the radiance jumps by more than 4x (the sun's disc, lamp faces).
  // Texture needs none: every texture is prefiltered to the pixel footprint. Decisions read only
  // the first pass, so the result is thread-independent.
  cv::Mat fine = out->radiance.clone();
  std::vector<int> count(h_, 0);
  cv::parallel_for_(cv::Range(0, h_), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      for (int u = 0; u < w_; ++u) {
        const int64_t id = edge_key[static_cast<size_t>(v) * w_ + u];
        const cv::Vec3f c = out->radiance.ptr<cv::Vec3f>(v)[u];
        const float lc = c[0] + c[1] + c[2];
        bool edge = false;
        const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
        for (int k = 0; k < 4 && !edge; ++k) {
          const int uu = u + du[k], vv = v + dv[k];
          if (uu < 0 || vv < 0 || uu >= w_ || vv >= h_) continue;
          if (edge_key[static_cast<size_t>(vv) * w_ + uu] != id) edge = true;
          const cv::Vec3f n = out->radiance.ptr<cv::Vec3f>(vv)[uu];
          const float ln = n[0] + n[1] + n[2];
          if (std::abs(ln - lc) > 3.0f * std::max(1e-6f, std::min(ln, lc)) + 1e-5f) edge = true;
        }
        if (!edge) continue;
        Vec3 acc = Vec3::Zero();
        const int tile = (v / kTile) * tiles_x_ + (u / kTile);
        for (int s = 0; s < 4; ++s) {
          const Vec2 r = ray_at(u + ((s & 1) ? 0.25 : -0.25), v + ((s & 2) ? 0.25 : -0.25));
          Hit hit;
          Vec3 rgb;
          double tir;
          sample(r.x(), r.y(), tile, &hit, &rgb, &tir);
          acc += rgb;
        }
        acc *= 0.25;
        fine.ptr<cv::Vec3f>(v)[u] = cv::Vec3f(acc.x(), acc.y(), acc.z());
        ++count[v];
      }
    }
  });
  out->radiance = fine;
  for (int c : count) out->supersampled_pixels += c;
}

}  // namespace vti::sequences
