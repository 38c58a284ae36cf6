// decant.render, decant.framing and the PNG reader and writer: the renderer of `decant
// render` (OSMesa, no GPU, no display), images as H x W x 3 uint8 arrays.
#include <map>
#include <mutex>
#include <optional>

#include "bindings.hpp"
#include "render/rollout.hpp"

namespace decant::python {

namespace {

using render::Image;

// One OSMesa context per image size, made on first use and kept (making one costs more
// than a frame). Used by one thread at a time; never destroyed (it outlives the interpreter).
render::Renderer& renderer_of_size(int width, int height) {
  static auto* renderers = new std::map<std::pair<int, int>, std::unique_ptr<render::Renderer>>();
  auto& slot = (*renderers)[{width, height}];
  if (!slot) slot = std::make_unique<render::Renderer>(width, height);
  return *slot;
}
std::mutex& renderer_mutex() {
  static auto* mutex = new std::mutex();
  return *mutex;
}

// What `decant render` frames when a rollout starts from this state without actions.
Box framing_of(const Simulation& sim) {
  const render::RenderView view = render::make_render_view(sim.model(), sim.state());
  return render::rollout_extent(view, sim.model().controllable_index(), nullptr, 0);
}

py::tuple box_to_python(const Box& b) {
  return py::make_tuple(py::make_tuple(b.min.x, b.min.y, b.min.z), py::make_tuple(b.max.x, b.max.y, b.max.z));
}

Box box_from_python(const py::handle& value) {
  try {
    const auto corners = py::cast<std::vector<std::vector<float>>>(value);
    if (corners.size() == 2 && corners[0].size() == 3 && corners[1].size() == 3)
      return {{corners[0][0], corners[0][1], corners[0][2]}, {corners[1][0], corners[1][1], corners[1][2]}};
  } catch (const py::cast_error&) {
  }
  throw std::invalid_argument("framing: expected ((xmin, ymin, zmin), (xmax, ymax, zmax))");
}

// (width, height), each side 16..16384 pixels as `decant render --size`.
std::pair<int, int> image_size(const py::handle& size) {
  if (!py::isinstance<py::sequence>(size) || py::isinstance<py::str>(size) || py::len(size) != 2)
    throw std::invalid_argument("render: size: expected (width, height), got " + type_name(size));
  const auto pair = py::reinterpret_borrow<py::sequence>(size);
  return {static_cast<int>(int_arg(pair[0], "render: size[0] (width)", 16, 16384)),
          static_cast<int>(int_arg(pair[1], "render: size[1] (height)", 16, 16384))};
}

py::array_t<std::uint8_t> image_to_python(Image&& image) {
  auto* owned = new std::vector<std::uint8_t>(std::move(image.rgb));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<std::uint8_t>*>(p); });
  return py::array_t<std::uint8_t>({image.height, image.width, 3}, owned->data(), free_when_done);
}

Image image_from_python(const py::array& array) {
  std::string shape;
  for (py::ssize_t k = 0; k < array.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(array.shape(k));
  if (!array.dtype().is(py::dtype::of<std::uint8_t>()) || array.ndim() != 3 || array.shape(2) != 3 ||
      array.shape(0) < 1 || array.shape(1) < 1)
    throw std::invalid_argument("image: expected an H x W x 3 array of uint8 (RGB), got shape (" + shape + ") of " +
                                std::string(py::str(array.dtype())));
  const auto pixels = py::array_t<std::uint8_t, py::array::c_style>::ensure(array);
  Image image(static_cast<int>(array.shape(1)), static_cast<int>(array.shape(0)));
  std::copy(pixels.data(), pixels.data() + pixels.size(), image.rgb.begin());
  return image;
}

}  // namespace

void bind_render(py::module_& m) {
  m.def(
      "render",
      [](PySimulation& sim, const std::optional<std::string>& camera, const py::object& size,
         const py::object& framing, bool colour_by_speed, const std::string& water) {
        if (water != "spheres" && water != "surface")
          throw std::invalid_argument("render: water: expected 'spheres' or 'surface', got '" + water + "'");
        if (water == "surface" && colour_by_speed)
          throw std::invalid_argument("render: colour_by_speed shades spheres; it does not apply to water='surface'");
        const auto [width, height] = image_size(size);
        const SceneDef& scene = sim.engine().model().scene();
        const std::string spec = camera ? *camera : scene.camera.empty() ? "side" : scene.camera;
        PySimulation::Busy busy(sim, "render");
        const Box box = framing.is_none() ? framing_of(sim.engine()) : box_from_python(framing);
        const render::Camera view_camera =
            render::camera_from_spec(spec, box, static_cast<float>(width) / static_cast<float>(height));
        render::Style style;
        style.colour_by_speed = colour_by_speed;
        if (water == "surface") style.water_look = render::WaterLook::Surface;
        Image image;
        {
          EngineCall call;
          std::lock_guard<std::mutex> lock(renderer_mutex());
          image = renderer_of_size(width, height)
                      .render(render::make_render_view(sim.engine().model(), sim.engine().state()), view_camera, style);
        }
        return image_to_python(std::move(image));
      },
      py::arg("sim"), py::arg("camera") = py::none(), py::arg("size") = py::make_tuple(720, 720),
      py::arg("framing") = py::none(), py::arg("colour_by_speed") = false, py::arg("water") = "spheres",
      "The state as `decant render` draws it: an H x W x 3 uint8 RGB array (size = (W, H)).\n"
      "water: 'spheres' (the default, as the paper's Figure 5) or 'surface' (a smoothed liquid surface, "
      "`decant render --water surface`).\n"
      "camera: 'side', 'three-quarter' or 'ex,ey,ez,tx,ty,tz[,fov]' (default: the scene's camera, else "
      "side); framing: the world box the preset cameras fit ((xmin, ymin, zmin), (xmax, ymax, zmax)); by "
      "default decant.framing(sim), which is what `decant render` frames when it starts from this state. "
      "To draw frames of one rollout with one camera, keep the framing of its first state.");
  m.def(
      "framing", [](PySimulation& sim) {
        PySimulation::Busy busy(sim, "framing");
        return box_to_python(framing_of(sim.engine()));
      },
      py::arg("sim"), "The box of the containers and the water: what the preset cameras frame.");
  m.def(
      "write_png", [](const py::object& path, const py::array& image) {
        const std::string text = path_text(path);
        check_output_path(text, "write_png: path");
        render::write_png(text, image_from_python(image));
      },
      py::arg("path"), py::arg("image"), "Writes an H x W x 3 uint8 array as an 8-bit RGB PNG, atomically.");
  m.def(
      "read_png",
      [](const py::object& path) {
        const std::string text = path_text(path);
        try {
          return image_to_python(reading_file(text, [&] { return render::read_png(text); }));
        } catch (const MissingFileError&) {
          throw;
        } catch (const std::runtime_error& e) {
          throw std::invalid_argument(e.what());  // a malformed input file
        }
      },
      py::arg("path"), "Reads an 8-bit RGB or RGBA PNG (alpha dropped) as an H x W x 3 uint8 array.");
}

}  // namespace decant::python
