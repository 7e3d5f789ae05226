// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "render.h"

#include <cairo.h>
#include <embree3/rtcore.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

namespace splinemesh {
namespace {

struct V {
  double x, y, z;
};
V Sub(V a, V b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V Add(V a, V b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V Mul(V a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double Dot(V a, V b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V Cross(V a, V b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V Normalized(V a) {
  const double l = std::sqrt(Dot(a, a));
  return l > 0 ? Mul(a, 1 / l) : a;
}
// The box of the vertices the triangles use (0 for none).
void UsedBox(const Mesh& m, double lo[3], double hi[3]) {
  bool first = true;
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = 0;
  for (uint32_t i : m.indices) {
    for (int k = 0; k < 3; ++k) {
      const double x = m.positions[3 * size_t(i) + k];
      lo[k] = first ? x : std::min(lo[k], x);
      hi[k] = first ? x : std::max(hi[k], x);
    }
    first = false;
  }
}
// Face f's (corners 3f..3f+2) cross product: its normal, twice its area long.
V FaceCross(const Mesh& m, size_t f) {
  const float* a = &m.positions[3 * size_t(m.indices[3 * f])];
  const float* b = &m.positions[3 * size_t(m.indices[3 * f + 1])];
  const float* c = &m.positions[3 * size_t(m.indices[3 * f + 2])];
  return Cross({double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]},
               {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]});
}

}  // namespace

int UpAxis(const Mesh& m) {
  double lo[3], hi[3];
  UsedBox(m, lo, hi);
  // support[k]: the area of the faces that face -axis k near the box's low
  // side (k = 1, 2: Y and Z).
  double support[3] = {0, 0, 0}, total = 0;
  const double cos_max = std::cos(25 * 3.14159265358979 / 180);
  for (size_t f = 0; 3 * f + 2 < m.indices.size(); ++f) {
    const V n = FaceCross(m, f);
    const double area2 = std::sqrt(Dot(n, n));
    if (!(area2 > 0)) continue;
    total += area2;
    const double nn[3] = {n.x / area2, n.y / area2, n.z / area2};
    for (int k = 1; k < 3; ++k) {
      double centroid = 0;
      for (int j = 0; j < 3; ++j) centroid += m.positions[3 * size_t(m.indices[3 * f + j]) + k];
      if (nn[k] < -cos_max && centroid / 3 <= lo[k] + 0.02 * (hi[k] - lo[k])) support[k] += area2;
    }
  }
  // Only the two conventions models come in, +Y (glTF's) and +Z; never
  // along an axis the model is flat in, whose low side is all of it. +Z
  // needs a clear base, else glTF's +Y; Y's base counts against it even
  // where Y is too flat to stand on.
  // Measured on the shared meshes (all +Y) and on copies turned to +Z: 2%
  // and 3 times keep all eleven at +Y (a car body's flat back faces -Z on
  // 1.2% of its area) and find +Z on four of five copies (the fifth, a cow
  // on thin legs, keeps +Y).
  const double largest = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const bool y_flat = hi[1] - lo[1] < 0.1 * largest, z_flat = hi[2] - lo[2] < 0.1 * largest;
  const bool z_up = !z_flat && (y_flat || support[2] > support[1]) && support[2] > 0.02 * total &&
                    support[2] > 3 * support[1];
  return z_up ? 4 : 2;
}

Camera CameraFor(const Mesh& m) {
  double lo[3], hi[3];
  UsedBox(m, lo, hi);
  Camera c;
  const V center = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  const double radius = 0.5 * std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                        (hi[2] - lo[2]) * (hi[2] - lo[2]));
  // Up: the axis the model stands on (UpAxis).
  const int up_axis = UpAxis(m) / 2;
  // Towards the box's largest face, turned a third of the way onto a
  // diagonal so that depth shows; a side face, not the top, unless the
  // model is flat along the up axis.
  const double extent[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  const bool flat = extent[up_axis] < 0.25 * std::max({extent[0], extent[1], extent[2]});
  int face_axis = -1;
  double face_area = -1;
  for (int k = 0; k < 3; ++k) {
    if (k == up_axis && !flat) continue;
    const double area = extent[(k + 1) % 3] * extent[(k + 2) % 3] + 1e-12;
    if (area > face_area) face_area = area, face_axis = k;
  }
  V face = {face_axis == 0 ? 1.0 : 0.0, face_axis == 1 ? 1.0 : 0.0, face_axis == 2 ? 1.0 : 0.0};
  // Of the two sides, the one whose visible faces turn most (a flat back
  // shows nothing).
  auto detail = [&](V d) {
    double score = 0;
    for (size_t f = 0; 3 * f + 2 < m.indices.size(); ++f) {
      const V n = FaceCross(m, f);
      const double area = std::sqrt(Dot(n, n));
      if (!(area > 0)) continue;
      const double facing = Dot(n, d) / area;  // > 0: towards the eye, for outward normals
      if (facing > 0) score += area * facing * (1 - facing);
    }
    return score;
  };
  // The diagonal rises along the up axis.
  double up[3] = {0, 0, 0}, diag[3] = {0.6, 0.6, 0.6};
  up[up_axis] = 1;
  diag[up_axis] = 0.5;
  const V diagonal = Normalized({diag[0], diag[1], diag[2]});
  V dir = Normalized(Add(Mul(face, 2.0), diagonal));
  const V other = Normalized(Add(Mul(face, -2.0), diagonal));
  if (detail(other) > detail(dir)) dir = other;
  const double dist = (radius > 0 ? radius : 1) / std::sin(0.5 * c.fov_degrees * 3.14159265358979 / 180) * 1.05;
  const V eye = Add(center, Mul(dir, dist));
  c.eye[0] = eye.x, c.eye[1] = eye.y, c.eye[2] = eye.z;
  c.target[0] = center.x, c.target[1] = center.y, c.target[2] = center.z;
  c.up[0] = up[0], c.up[1] = up[1], c.up[2] = up[2];
  return c;
}

void HeatColor(double t, float rgb[3]) {
  // Piecewise linear through five stops (a "jet"-like map without its
  // dark ends, so that the shading still reads).
  static const float kStops[5][3] = {{0.15f, 0.25f, 0.85f}, {0.1f, 0.7f, 0.9f}, {0.3f, 0.8f, 0.3f},
                                     {0.95f, 0.85f, 0.2f}, {0.9f, 0.15f, 0.1f}};
  t = std::clamp(std::isfinite(t) ? t : 1.0, 0.0, 1.0) * 4;
  const int i = std::min(3, int(t));
  const float f = float(t - i);
  for (int k = 0; k < 3; ++k) rgb[k] = kStops[i][k] + f * (kStops[i + 1][k] - kStops[i][k]);
}

Result<Image> RenderMesh(const Mesh& m, const Camera& cam, int width, int height, const std::vector<float>* vertex_rgb) {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192) return InvalidArgument("render: bad image size");
  if (vertex_rgb != nullptr && vertex_rgb->size() != size_t(m.num_vertices()) * 3) {
    return InvalidArgument("render: vertex colours do not match the vertices");
  }
  Image img;
  img.width = width;
  img.height = height;
  img.rgb.assign(size_t(width) * height * 3, 255);
  if (m.num_faces() == 0) return img;
  std::unique_ptr<RTCDeviceTy, void (*)(RTCDevice)> device(rtcNewDevice("threads=1"), rtcReleaseDevice);
  if (!device) return Internal("Embree: cannot create a device");
  std::unique_ptr<RTCSceneTy, void (*)(RTCScene)> scene(rtcNewScene(device.get()), rtcReleaseScene);
  RTCGeometry geom = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
  float* vb = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.num_vertices()));
  unsigned* ib = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.num_faces()));
  if (vb == nullptr || ib == nullptr) {
    rtcReleaseGeometry(geom);
    return Internal("Embree: cannot allocate buffers");
  }
  std::copy(m.positions.begin(), m.positions.end(), vb);
  for (size_t i = 0; i < m.indices.size(); ++i) {
    if (m.indices[i] >= m.num_vertices()) {
      rtcReleaseGeometry(geom);
      return InvalidArgument("render: index out of range");
    }
    ib[i] = m.indices[i];
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene.get(), geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene.get());

  const V eye = {cam.eye[0], cam.eye[1], cam.eye[2]}, target = {cam.target[0], cam.target[1], cam.target[2]};
  const V forward = Normalized(Sub(target, eye));
  const V right = Normalized(Cross(forward, {cam.up[0], cam.up[1], cam.up[2]}));
  const V up = Cross(right, forward);
  const double half = std::tan(0.5 * cam.fov_degrees * 3.14159265358979 / 180);
  const double aspect = double(width) / height;
  // Lights fixed to the camera: a key from the upper left, a fill from the right.
  const V back = Mul(forward, -1);
  const V key = Normalized(Add(Add(Mul(back, 0.6), Mul(up, 0.8)), Mul(right, -0.4)));
  const V fill = Normalized(Add(Add(Mul(back, 0.8), Mul(up, 0.2)), Mul(right, 0.6)));
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double sx = (2 * (x + 0.5) / width - 1) * half * aspect, sy = (1 - 2 * (y + 0.5) / height) * half;
      const V d = Normalized(Add(forward, Add(Mul(right, sx), Mul(up, sy))));
      RTCRayHit rh;
      rh.ray.org_x = float(eye.x), rh.ray.org_y = float(eye.y), rh.ray.org_z = float(eye.z);
      rh.ray.dir_x = float(d.x), rh.ray.dir_y = float(d.y), rh.ray.dir_z = float(d.z);
      rh.ray.tnear = 0;
      rh.ray.tfar = std::numeric_limits<float>::infinity();
      rh.ray.mask = 0xFFFFFFFF;
      rh.ray.flags = 0;
      rh.ray.time = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene.get(), &ctx, &rh);
      uint8_t* px = &img.rgb[(size_t(y) * width + x) * 3];
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
        const uint8_t g = uint8_t(235 + 20 * y / height);  // light background gradient
        px[0] = px[1] = px[2] = g;
        continue;
      }
      // Flat shading: the face normal, towards the viewer (two-sided).
      V n = Normalized({rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z});
      if (Dot(n, d) > 0) n = Mul(n, -1);
      const double diffuse = 0.75 * std::max(0.0, Dot(n, key)) + 0.25 * std::max(0.0, Dot(n, fill));
      const V h = Normalized(Sub(key, d));
      const double spec = 0.25 * std::pow(std::max(0.0, Dot(n, h)), 40);
      double base[3] = {0.78, 0.80, 0.86};
      if (vertex_rgb != nullptr) {
        const size_t f = rh.hit.primID;
        const double w[3] = {1.0 - rh.hit.u - rh.hit.v, rh.hit.u, rh.hit.v};
        for (int k = 0; k < 3; ++k) {
          base[k] = 0;
          for (int j = 0; j < 3; ++j) base[k] += w[j] * (*vertex_rgb)[3 * size_t(m.indices[3 * f + j]) + k];
        }
      }
      for (int k = 0; k < 3; ++k) {
        const double c = 0.12 + base[k] * diffuse + spec;
        px[k] = uint8_t(std::clamp(c, 0.0, 1.0) * 255 + 0.5);
      }
    }
  }
  return img;
}

Status DrawLabel(Image* img, const std::vector<std::string>& lines) {
  if (lines.empty()) return Status::Ok();
  if (img->width <= 0 || img->height <= 0 || img->rgb.size() != size_t(img->width) * img->height * 3) {
    return InvalidArgument("label: bad image");
  }
  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, img->width, img->height), cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) return Internal("label: cairo surface");
  // RGB24: a native-endian 32-bit word per pixel, 0x00RRGGBB.
  auto pixel = [&](int x, int y) {
    return reinterpret_cast<uint32_t*>(cairo_image_surface_get_data(surface.get()) +
                                       size_t(y) * size_t(cairo_image_surface_get_stride(surface.get()))) +
           x;
  };
  cairo_surface_flush(surface.get());
  for (int y = 0; y < img->height; ++y) {
    for (int x = 0; x < img->width; ++x) {
      const uint8_t* p = &img->rgb[(size_t(y) * img->width + x) * 3];
      *pixel(x, y) = (uint32_t(p[0]) << 16) | (uint32_t(p[1]) << 8) | p[2];
    }
  }
  cairo_surface_mark_dirty(surface.get());
  std::unique_ptr<cairo_t, void (*)(cairo_t*)> cr(cairo_create(surface.get()), cairo_destroy);
  cairo_select_font_face(cr.get(), "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  constexpr double kSize = 18, kLine = 22, kPad = 6;
  cairo_set_font_size(cr.get(), kSize);
  double width = 0;
  for (const std::string& l : lines) {
    cairo_text_extents_t e;
    cairo_text_extents(cr.get(), l.c_str(), &e);
    width = std::max(width, e.x_advance);
  }
  cairo_set_source_rgba(cr.get(), 1, 1, 1, 0.8);
  cairo_rectangle(cr.get(), 0, 0, width + 2 * kPad, kLine * double(lines.size()) + 2 * kPad);
  cairo_fill(cr.get());
  cairo_set_source_rgb(cr.get(), 0.1, 0.1, 0.12);
  for (size_t i = 0; i < lines.size(); ++i) {
    cairo_move_to(cr.get(), kPad, kPad + kLine * double(i) + kSize);
    cairo_show_text(cr.get(), lines[i].c_str());
  }
  cairo_surface_flush(surface.get());
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) return Internal("label: cairo drawing");
  for (int y = 0; y < img->height; ++y) {
    for (int x = 0; x < img->width; ++x) {
      const uint32_t v = *pixel(x, y);
      uint8_t* p = &img->rgb[(size_t(y) * img->width + x) * 3];
      p[0] = uint8_t(v >> 16), p[1] = uint8_t(v >> 8), p[2] = uint8_t(v);
    }
  }
  return Status::Ok();
}

Image SideBySide(const std::vector<Image>& images) {
  Image out;
  if (images.empty()) return out;
  constexpr int kGap = 4;
  for (const Image& i : images) {
    out.width += i.width;
    out.height = std::max(out.height, i.height);
  }
  out.width += kGap * int(images.size() - 1);
  out.rgb.assign(size_t(out.width) * out.height * 3, 255);
  int x0 = 0;
  for (const Image& i : images) {
    for (int y = 0; y < i.height; ++y) {
      std::copy(i.rgb.begin() + size_t(y) * i.width * 3, i.rgb.begin() + size_t(y + 1) * i.width * 3,
                out.rgb.begin() + (size_t(y) * out.width + x0) * 3);
    }
    x0 += i.width + kGap;
  }
  return out;
}

Status WritePng(const std::string& path, const Image& img) {
  if (img.width <= 0 || img.height <= 0 || img.rgb.size() != size_t(img.width) * img.height * 3) {
    return InvalidArgument("png: empty or inconsistent image");
  }
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "wb"), std::fclose);
  if (!f) return InvalidArgument("cannot write " + path);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return Internal("libpng: cannot create a writer");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return Internal("libpng: writing " + path + " failed");
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, png_uint_32(img.width), png_uint_32(img.height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < img.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(&img.rgb[size_t(y) * img.width * 3]));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return Status::Ok();
}

}  // namespace splinemesh
