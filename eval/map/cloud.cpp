// PCL's templates are instantiated here for the map's own point type.
#define PCL_NO_PRECOMPILE
#include "eval/map/cloud.hpp"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/common/common.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <array>
#include <cmath>
#include <filesystem>

#include "core/common/error.hpp"

namespace vti::map {

/// x y z, packed rgb, apparent temperature [K] (NaN without a radiometric calibration), raw counts.
struct EIGEN_ALIGN16 ThermalPoint {
  PCL_ADD_POINT4D;
  PCL_ADD_RGB;
  float temperature;
  float intensity;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

}  // namespace vti::map

POINT_CLOUD_REGISTER_POINT_STRUCT(vti::map::ThermalPoint,
                                  (float, x, x)(float, y, y)(float, z, z)(std::uint32_t, rgba, rgba)(
                                      float, temperature, temperature)(float, intensity, intensity))

namespace vti::map {

namespace {
using Cloud = pcl::PointCloud<ThermalPoint>;

Cloud::Ptr to_pcl(const std::vector<ColouredPoint>& in) {
  Cloud::Ptr c(new Cloud);
  c->reserve(in.size());
  for (const auto& p : in) {
    ThermalPoint q;
    q.x = static_cast<float>(p.p.x());
    q.y = static_cast<float>(p.p.y());
    q.z = static_cast<float>(p.p.z());
    q.r = p.rgb[0];
    q.g = p.rgb[1];
    q.b = p.rgb[2];
    q.a = p.has_rgb ? 255 : 0;  // alpha 0: no colour observed
    q.temperature = p.temperature_k;
    q.intensity = p.counts;
    c->push_back(q);
  }
  return c;
}

std::vector<ColouredPoint> from_pcl(const Cloud& c) {
  std::vector<ColouredPoint> out;
  out.reserve(c.size());
  for (const auto& q : c) {
    ColouredPoint p;
    p.p = Vec3(q.x, q.y, q.z);
    p.rgb = {q.r, q.g, q.b};
    p.has_rgb = q.a >= 128;  // a voxel mixing coloured and uncoloured points keeps colour if most have it
    p.temperature_k = q.temperature;
    p.counts = q.intensity;
    out.push_back(p);
  }
  return out;
}
}  // namespace

std::vector<ColouredPoint> filter_cloud(const std::vector<ColouredPoint>& in, const MapOptions& o, FilterCounts* n) {
  Cloud::Ptr c = to_pcl(in);
  n->input = c->size();
  require(!c->empty(), "no points to filter");
  ThermalPoint lo, hi;
  pcl::getMinMax3D(*c, lo, hi);
  double cells = 1;
  for (int k = 0; k < 3; ++k) cells *= std::floor((hi.data[k] - lo.data[k]) / o.voxel_m) + 1;
  // PCL's voxel grid indexes the cells of the bounding box with 32-bit integers.
  require(cells < 2.0e9, "the map's extent holds " + std::to_string(static_cast<long long>(cells)) +
                             " voxels of " + std::to_string(o.voxel_m) + " m, beyond PCL's voxel grid: use a larger --voxel",
          {"", 0, "--voxel"});
  Cloud::Ptr voxel(new Cloud);
  pcl::VoxelGrid<ThermalPoint> vg;
  vg.setInputCloud(c);
  vg.setLeafSize(static_cast<float>(o.voxel_m), static_cast<float>(o.voxel_m), static_cast<float>(o.voxel_m));
  vg.setSaveLeafLayout(true);
  vg.filter(*voxel);
  n->after_voxel = voxel->size();
  // PCL averages x y z (and packed rgb) per voxel, but leaves our own fields unset: each voxel's
  // temperature, counts, colour and colour flag are the means of its points, taken here.
  std::vector<std::array<double, 7>> sum(voxel->size(), std::array<double, 7>{});
  for (const auto& q : *c) {
    const int k = vg.getCentroidIndex(q);
    if (k < 0 || static_cast<size_t>(k) >= sum.size()) continue;
    auto& s = sum[static_cast<size_t>(k)];
    const double v[7] = {q.temperature, q.intensity, double(q.r), double(q.g), double(q.b), double(q.a), 1.0};
    for (int i = 0; i < 7; ++i) s[i] += v[i];
  }
  for (size_t k = 0; k < voxel->size(); ++k) {
    const auto& s = sum[k];
    if (s[6] == 0) continue;
    auto& q = (*voxel)[k];
    q.temperature = static_cast<float>(s[0] / s[6]);
    q.intensity = static_cast<float>(s[1] / s[6]);
    q.r = static_cast<uint8_t>(std::lround(s[2] / s[6]));
    q.g = static_cast<uint8_t>(std::lround(s[3] / s[6]));
    q.b = static_cast<uint8_t>(std::lround(s[4] / s[6]));
    q.a = static_cast<uint8_t>(std::lround(s[5] / s[6]));
  }
  Cloud::Ptr kept(new Cloud);
  if (static_cast<int>(voxel->size()) > o.outlier_neighbours) {
    pcl::StatisticalOutlierRemoval<ThermalPoint> sor;
    sor.setInputCloud(voxel);
    sor.setMeanK(o.outlier_neighbours);
    sor.setStddevMulThresh(o.outlier_std);
    sor.filter(*kept);
  } else {
    kept = voxel;  // too few points for the statistics
  }
  n->after_outliers = kept->size();
  return from_pcl(*kept);
}

void write_cloud(const std::vector<ColouredPoint>& points, const std::string& stem) {
  const Cloud::Ptr c = to_pcl(points);
  c->width = static_cast<uint32_t>(c->size());
  c->height = 1;
  std::filesystem::create_directories(std::filesystem::path(stem).parent_path());
  const std::string pcd = stem + ".pcd", ply = stem + ".ply";
  require(pcl::io::savePCDFileBinary(pcd, *c) == 0, "cannot write the PCD file", {pcd});
  pcl::PLYWriter w;
  require(w.write(ply, *c, true, false) == 0, "cannot write the PLY file", {ply});
}

std::vector<ColouredPoint> read_cloud_pcd(const std::string& path) {
  Cloud c;
  require(std::filesystem::is_regular_file(path), "cannot open the PCD file", {path});
  require(pcl::io::loadPCDFile(path, c) == 0, "unreadable PCD file", {path});
  return from_pcl(c);
}

}  // namespace vti::map
