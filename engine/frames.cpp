#include "engine/frames.hpp"

#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "engine/atomic_file.hpp"

namespace decant {

static_assert(std::endian::native == std::endian::little, "PLY frames are written little-endian");

std::string frame_file_name(std::int64_t step) {
  char name[64];
  std::snprintf(name, sizeof name, "frame_%06lld.ply", static_cast<long long>(step));
  return name;
}

void write_ply_frame(const std::string& path, const Model& model, const State& state) {
  std::ostringstream header;
  header << std::setprecision(9);
  header << "ply\nformat binary_little_endian 1.0\n";
  header << "comment decant frame step " << state.step << " time " << state.time << "\n";
  const auto& containers = model.containers();
  for (std::size_t c = 0; c < containers.size(); ++c) {
    const ContainerGeometry& g = containers[c];
    const Pose& p = state.container_poses[c];
    header << "comment decant container " << g.name() << " inner " << g.inner_size().x << " "
           << g.inner_size().y << " " << g.inner_size().z << " wall " << g.wall_thickness() << " pose "
           << p.x << " " << p.y << " " << p.z << " " << p.theta << " controllable "
           << (g.controllable() ? 1 : 0) << "\n";
  }
  header << "element vertex " << state.size() << "\n";
  for (const char* name : {"x", "y", "z", "vx", "vy", "vz"}) header << "property float " << name << "\n";
  header << "property uint id\nend_header\n";

  std::string body(state.size() * 28, '\0');
  char* out = body.data();
  for (std::size_t i = 0; i < state.size(); ++i) {
    const float values[6] = {state.x[i], state.y[i], state.z[i], state.vx[i], state.vy[i], state.vz[i]};
    std::memcpy(out, values, sizeof values);
    std::memcpy(out + 24, &state.id[i], 4);
    out += 28;
  }
  write_file_atomically(path, header.str() + body);
}

Frame read_ply_frame(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the file");
  auto fail = [&](const std::string& why) -> void { throw std::runtime_error(path + ": " + why); };
  std::string line;
  std::getline(in, line);
  if (line != "ply") fail("not a PLY file");
  Frame frame;
  std::size_t count = 0;
  struct Property {
    std::string name, type;
  };
  std::vector<Property> properties;
  bool in_vertex = false, binary = false;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      std::string format;
      words >> format;
      if (format != "binary_little_endian") fail("only binary_little_endian PLY is supported");
      binary = true;
    } else if (word == "comment") {
      std::string tag, kind;
      words >> tag >> kind;
      if (tag != "decant") continue;
      if (kind == "frame") {
        std::string k1, k2;
        words >> k1 >> frame.step >> k2 >> frame.time;
      } else if (kind == "container") {
        FrameContainer c;
        std::string k;
        int controllable = 0;
        words >> c.name >> k >> c.inner_size.x >> c.inner_size.y >> c.inner_size.z >> k >> c.wall_thickness >> k >>
            c.pose.x >> c.pose.y >> c.pose.z >> c.pose.theta >> k >> controllable;
        if (!words) fail("malformed container comment: " + line);
        c.controllable = controllable != 0;
        frame.containers.push_back(c);
      }
    } else if (word == "element") {
      std::string name;
      words >> name;
      in_vertex = name == "vertex";
      if (in_vertex) words >> count;
      else fail("unsupported element '" + name + "' (only vertex)");
    } else if (word == "property" && in_vertex) {
      Property p;
      words >> p.type >> p.name;
      properties.push_back(p);
    } else if (word == "end_header") {
      break;
    }
  }
  if (!binary) fail("missing format line");
  std::vector<int> offset_of(properties.size());
  int stride = 0, ix = -1, iy = -1, iz = -1, ivx = -1, ivy = -1, ivz = -1, iid = -1;
  for (std::size_t k = 0; k < properties.size(); ++k) {
    const Property& p = properties[k];
    int size = 0;
    if (p.type == "float" || p.type == "float32" || p.type == "uint" || p.type == "uint32" || p.type == "int")
      size = 4;
    else if (p.type == "double" || p.type == "float64")
      size = 8;
    else if (p.type == "uchar" || p.type == "uint8" || p.type == "char")
      size = 1;
    else
      fail("unsupported property type '" + p.type + "'");
    offset_of[k] = stride;
    stride += size;
    const bool is_float = p.type == "float" || p.type == "float32";
    if (p.name == "x" && is_float) ix = static_cast<int>(k);
    if (p.name == "y" && is_float) iy = static_cast<int>(k);
    if (p.name == "z" && is_float) iz = static_cast<int>(k);
    if (p.name == "vx" && is_float) ivx = static_cast<int>(k);
    if (p.name == "vy" && is_float) ivy = static_cast<int>(k);
    if (p.name == "vz" && is_float) ivz = static_cast<int>(k);
    if (p.name == "id" && (p.type == "uint" || p.type == "uint32")) iid = static_cast<int>(k);
  }
  if (ix < 0 || iy < 0 || iz < 0) fail("vertices need float x, y and z properties");
  std::vector<char> data(count * static_cast<std::size_t>(stride));
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (static_cast<std::size_t>(in.gcount()) != data.size()) fail("truncated vertex data");
  auto get = [&](std::size_t i, int k) {
    float v;
    std::memcpy(&v, data.data() + i * stride + offset_of[k], 4);
    return v;
  };
  for (std::size_t i = 0; i < count; ++i) {
    frame.x.push_back(get(i, ix));
    frame.y.push_back(get(i, iy));
    frame.z.push_back(get(i, iz));
    frame.vx.push_back(ivx >= 0 ? get(i, ivx) : 0.0f);
    frame.vy.push_back(ivy >= 0 ? get(i, ivy) : 0.0f);
    frame.vz.push_back(ivz >= 0 ? get(i, ivz) : 0.0f);
    std::uint32_t id = static_cast<std::uint32_t>(i);
    if (iid >= 0) std::memcpy(&id, data.data() + i * stride + offset_of[iid], 4);
    frame.id.push_back(id);
  }
  return frame;
}

FrameExporter::FrameExporter(std::string directory, const Model& model, int every)
    : directory_(std::move(directory)), model_(model), every_(std::max(1, every)) {
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec) throw std::runtime_error(directory_ + ": cannot create the directory: " + ec.message());
  const std::string csv_path = (std::filesystem::path(directory_) / "measure.csv").string();
  csv_.open(csv_path, std::ios::trunc);
  if (!csv_) throw std::runtime_error(csv_path + ": cannot write");
  csv_ << "step,time,x,z,theta";
  for (const ContainerGeometry& c : model.containers()) csv_ << ",in_" << c.name();
  csv_ << ",spilled\n" << std::flush;
}

void FrameExporter::maybe_export(const State& state) {
  if (state.step == 0 || state.step % every_ == 0) export_frame(state);
}

void FrameExporter::export_frame(const State& state) {
  write_ply_frame((std::filesystem::path(directory_) / frame_file_name(state.step)).string(), model_, state);
  const Measurement m = measure(model_, state);
  std::ostringstream row;
  row << std::setprecision(9) << state.step << "," << state.time << "," << m.controllable_pose.x << ","
      << m.controllable_pose.z << "," << m.controllable_pose.theta;
  for (double f : m.fraction_in) row << "," << f;
  row << "," << m.spilled << "\n";
  csv_ << row.str() << std::flush;  // whole rows only: an interrupted run leaves a valid CSV
  if (!csv_) throw std::runtime_error(directory_ + "/measure.csv: write failed");
  ++frames_;
}

}  // namespace decant
