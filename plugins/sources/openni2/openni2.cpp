// openni2.cpp — the openni2 source stage and the plugin's manifest.
#include "openni2.hpp"

#include "played_file.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <regex>
#include <string>

#include <OpenNI.h>
#include <opencv2/imgproc.hpp>

#include <plexus/contract.hpp>
#include <plexus/error.hpp>
#include <plexus/plugin_export.hpp>
#include <plexus/types/images.hpp>

namespace plexus::sources {

namespace {

const char* stream_name(openni::SensorType type) {
  return type == openni::SENSOR_DEPTH ? "depth" : "color";
}

// Units per metre of a depth pixel format; 0 for formats this stage cannot convert.
double depth_units_per_metre(openni::PixelFormat format) {
  switch (format) {
    case openni::PIXEL_FORMAT_DEPTH_1_MM: return 1000.0;
    case openni::PIXEL_FORMAT_DEPTH_100_UM: return 10000.0;
    default: return 0.0;
  }
}

bool is_depth_format(openni::PixelFormat format) { return depth_units_per_metre(format) > 0.0; }

// A stream's horizontal and vertical fields of view, radians.
struct FieldOfView {
  double horizontal = 0.0, vertical = 0.0;
  bool valid() const {
    return horizontal > 0.0 && horizontal < M_PI && vertical > 0.0 && vertical < M_PI;
  }
};

FieldOfView field_of_view(const openni::VideoStream& stream) {
  return {stream.getHorizontalFieldOfView(), stream.getVerticalFieldOfView()};
}

// Pinhole intrinsics from fields of view, centred principal point.
plexus::PinholeIntrinsics intrinsics_from_fov(const FieldOfView& fov, int width, int height) {
  plexus::PinholeIntrinsics k;
  k.fx = width / (2.0 * std::tan(fov.horizontal / 2.0));
  k.fy = height / (2.0 * std::tan(fov.vertical / 2.0));
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  return k;
}

// fx, fy, cx, cy when all four are given, nothing when none is; ParamError on the first
// missing one otherwise.
std::optional<plexus::PinholeIntrinsics> calibrated_intrinsics(const plexus::Params& params) {
  const char* names[] = {"fx", "fy", "cx", "cy"};
  int given = 0;
  for (const char* name : names) given += params.has(name);
  if (given == 0) return std::nullopt;
  for (const char* name : names)
    if (!params.has(name))
      throw plexus::ParamError(name, std::string("give all four intrinsics fx, fy, cx, cy or "
                                                 "none; `") + name + "` is missing");
  return plexus::PinholeIntrinsics{params.real("fx"), params.real("fy"), params.real("cx"),
                                   params.real("cy")};
}

// Whether a stream already runs in `wanted`: then no setVideoMode, which some drivers (OpenNI2's
// DummyDevice) do not implement.
bool same_mode(const openni::VideoMode& current, const openni::VideoMode& wanted) {
  return current.getResolutionX() == wanted.getResolutionX() &&
         current.getResolutionY() == wanted.getResolutionY() &&
         current.getFps() == wanted.getFps() &&
         current.getPixelFormat() == wanted.getPixelFormat();
}

std::string describe_mode(const openni::VideoMode& m) {
  return std::to_string(m.getResolutionX()) + "x" + std::to_string(m.getResolutionY()) + "@" +
         std::to_string(m.getFps());
}

}  // namespace

std::vector<std::string> attached_device_uris() {
  ensure_openni_initialized();
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  std::vector<std::string> uris;
  for (int i = 0; i < devices.getSize(); ++i) {
    const std::string uri = devices[i].getUri();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(uri, ec)) uris.push_back(uri);
  }
  return uris;
}

DepthMode parse_depth_mode(const std::string& text) {
  static const std::regex pattern(R"(\s*(\d+)\s*x\s*(\d+)\s*@\s*(\d+)\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, pattern))
    throw plexus::ParamError("depth_mode", "depth_mode '" + text +
                                               "' is not of the form WxH@fps, e.g. 640x480@30");
  DepthMode mode{std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3])};
  if (mode.width <= 0 || mode.height <= 0 || mode.fps <= 0)
    throw plexus::ParamError("depth_mode",
                             "depth_mode '" + text + "' has a zero dimension or rate");
  return mode;
}

struct OpenNI2Source::Device {
  // A recording plays through `file`; a live sensor through `live` and the owned streams.
  std::unique_ptr<PlayedFile> file;
  openni::Device live;
  openni::VideoStream live_depth;
  openni::VideoStream live_color;
  openni::VideoStream* depth = nullptr;  // the stream in use, in `file` or `live_depth`
  openni::VideoStream* color = nullptr;  // null when there is no colour stream
  std::optional<plexus::PinholeIntrinsics> calibrated;  // fx fy cx cy given, for depth
  FieldOfView depth_fov;
  FieldOfView color_fov;
  bool closed = false;
  int depth_frames_total = 0;  // recordings only
  int color_frames_total = 0;  // recordings only
  int depth_frames_read = 0;
  int color_frames_read = 0;
  std::int64_t color_frames_sent = 0;
  double frame_timeout = 2.0;  // s
  bool stalled = false;        // a recording delivered no frame in time: it ends on the next tick
  std::string source;          // uri or file, for messages

  ~Device() { close(); }

  bool recording() const { return file != nullptr; }

  // The depth camera's intrinsics for a width × height image: the calibrated ones when given,
  // else from the stream's field of view.
  plexus::PinholeIntrinsics depth_intrinsics(int width, int height) const {
    return calibrated ? *calibrated : intrinsics_from_fov(depth_fov, width, height);
  }
  // The colour camera's: from its field of view, else (recordings, the kinect_oni fixture
  // among them, may store none) the depth camera's scaled to the colour image, since Kinect's
  // two cameras see about the same field.
  plexus::PinholeIntrinsics color_intrinsics(int width, int height, int depth_width,
                                             int depth_height) const {
    if (color_fov.valid()) return intrinsics_from_fov(color_fov, width, height);
    plexus::PinholeIntrinsics k = depth_intrinsics(depth_width, depth_height);
    const double sx = double(width) / depth_width, sy = double(height) / depth_height;
    return {k.fx * sx, k.fy * sy, (k.cx + 0.5) * sx - 0.5, (k.cy + 0.5) * sy - 0.5};
  }

  // Ends playback or capture in one order: streams stopped, a pause, streams destroyed, device
  // closed (a recording through PlayedFile: see played_file.hpp for why).
  void close() {
    if (closed) return;
    closed = true;
    if (file) {
      file->close();
      return;
    }
    // Drivers stop their frame threads without joining them (OpenNI2's own DummyDevice
    // deletes a stream its thread may still be about to use): the same pause as a file's.
    for (openni::VideoStream* s : {&live_depth, &live_color})
      if (s->isValid()) s->stop();
    if (live_depth.isValid()) wait_for_driver_threads();
    for (openni::VideoStream* s : {&live_depth, &live_color})
      if (s->isValid()) s->destroy();
    if (live.isValid()) live.close();
  }

  // Reads frame `number` (from 1) of `stream`, which must arrive within frame_timeout and be
  // what its header says (format, size; for a recording, its number in the file).
  void read(openni::VideoStream& stream, openni::VideoFrameRef& frame, int number, int total) {
    const openni::SensorType type = stream.getSensorInfo().getSensorType();
    await(stream, stream_name(type), number, total);
    if (stream.readFrame(&frame) != openni::STATUS_OK || !frame.isValid())
      throw plexus::Error(std::string("openni2: reading the ") + stream_name(type) +
                          " stream of '" + source + "' failed: " + openni_error());
    require_usable(frame, type, number, total);
  }

  // Waits for `stream`'s next frame. readFrame itself waits for ever; waitForAnyStream pokes a
  // recording's player (its manual trigger, speed -1) while it waits, so a recording delivers
  // within the wait too. A recording loses a frame when OpenNI2 cannot decode it (a damaged
  // JPEG, say, which the check before opening does not decode): the player goes on to the
  // next record, so the next frame comes in its place (require_usable), or none if it was the
  // last.
  void await(openni::VideoStream& stream, const char* name, int number, int total) {
    openni::VideoStream* streams[] = {&stream};
    int ready = -1;
    const int timeout_ms = static_cast<int>(std::lround(frame_timeout * 1000.0));
    if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, timeout_ms) == openni::STATUS_OK)
      return;
    const std::string within = " within " + plexus::format_number(frame_timeout) + " s";
    if (!recording())
      throw plexus::Error(std::string("openni2: no frame from the ") + name + " stream of '" +
                          source + "'" + within);
    stalled = true;
    throw plexus::Error("openni2: recording '" + source + "' delivered no " + name + " frame " +
                        std::to_string(number) + " of " + std::to_string(total) + within +
                        ": OpenNI2 dropped it (damaged data it could not decode); the "
                        "recording ends here");
  }

  void require_usable(const openni::VideoFrameRef& frame, openni::SensorType type, int number,
                      int total) {
    const char* name = stream_name(type);
    // A recording's frames carry their number in the file; a gap is a dropped frame.
    if (recording() && frame.getFrameIndex() != number) {
      stalled = true;
      throw plexus::Error("openni2: recording '" + source + "' lost its " + name + " frame " +
                          std::to_string(number) + " of " + std::to_string(total) +
                          " (numbered from 1, as in the file): OpenNI2 delivered frame " +
                          std::to_string(frame.getFrameIndex()) +
                          " in its place (it drops a frame whose data it cannot decode); the "
                          "recording ends here");
    }
    const openni::PixelFormat format = frame.getVideoMode().getPixelFormat();
    const bool depth = type == openni::SENSOR_DEPTH;
    if (depth ? !is_depth_format(format) : format != openni::PIXEL_FORMAT_RGB888)
      throw plexus::Error(std::string("openni2: ") + name + " stream of '" + source +
                          "' has pixel format " + std::to_string(format) +
                          (depth ? ", not 1 mm or 100 um" : ", not RGB888"));
    // OpenNI2 hands out what the file or driver delivered, cut to the stream's frame buffer: a
    // frame smaller than its size says would be read past its end.
    const std::int64_t rows = frame.getHeight(), stride = frame.getStrideInBytes();
    const std::int64_t row_bytes = std::int64_t(frame.getWidth()) * (depth ? 2 : 3);
    if (rows <= 0 || row_bytes <= 0 || stride < row_bytes || frame.getDataSize() < rows * stride)
      throw plexus::Error(std::string("openni2: ") + name + " frame " + std::to_string(number) +
                          " of '" + source + "' holds " + std::to_string(frame.getDataSize()) +
                          " bytes for " + std::to_string(frame.getWidth()) + "x" +
                          std::to_string(rows) + " pixels in rows of " + std::to_string(stride) +
                          " bytes");
  }
};

OpenNI2Source::OpenNI2Source() = default;
OpenNI2Source::~OpenNI2Source() { close(); }

void OpenNI2Source::close() { device_.reset(); }

namespace {

// What the parameters say on their own, before any device or file is opened.
void check_params(const plexus::Params& params) {
  if (params.has("file") && !params.string("uri").empty())
    throw plexus::ParamError("file", "give either `uri` or `file`, not both");
  parse_depth_mode(params.string("depth_mode"));
  calibrated_intrinsics(params);
}

}  // namespace

plexus::StageContract OpenNI2Source::contract() {
  using plexus::ParamSpec;
  return plexus::ContractBuilder("openni2", plexus::StageKind::source)
      .doc("Depth (and colour) frames from an OpenNI2 device (Kinect, Xtion, PrimeSense) or an "
           ".oni recording, through OpenNI2. A recording plays once and ends after its last "
           "depth frame; intrinsics come from the streams' fields of view.")
      .output<plexus::DepthImage>("depth",
                                  "CV_16UC1; depth_scale 1000 (1 mm format) or 10000 (100 um); "
                                  "0 = no return; stamp from the frame timestamp")
          .has(plexus::property::frame, "camera")
      .output<plexus::ColorImage>("color",
                                  "BGR from the RGB888 colour stream, read on the same tick as "
                                  "depth; only when `color` is on and the source has one")
          .has(plexus::property::frame, "camera")
          .only_when("color", "true")
      .param(ParamSpec::string("uri", "")
                 .doc("device URI (as OpenNI2 lists it); empty: the first attached device. "
                      "Exclusive with `file`"))
      .param(ParamSpec::input_path("file").doc(
          "an .oni recording to play instead of a device; its structure is checked before "
          "OpenNI2 reads it"))
      .param(ParamSpec::string("depth_mode", "640x480@30")
                 .doc("WxH@fps of a device's depth stream; a recording plays what it holds"))
      .param(ParamSpec::boolean("color", true)
                 .doc("open the colour stream when the device or recording has one"))
      .param(ParamSpec::real("fx").unit("px").at_least(1e-6).doc(
          "calibrated depth intrinsics (all four or none): they replace the ones derived from "
          "the stream's field of view, and are needed when it reports none"))
      .param(ParamSpec::real("fy").unit("px").at_least(1e-6).doc("with fx: focal length"))
      .param(ParamSpec::real("cx").unit("px").doc("with fx: principal point"))
      .param(ParamSpec::real("cy").unit("px").doc("with fx: principal point"))
      .param(ParamSpec::real("frame_timeout", 2.0).unit("s").range(0.01, 60.0).doc(
          "how long a frame may take to arrive; then a device is an error, and a recording "
          "(whose frame OpenNI2 dropped as undecodable) an error and its end"))
      .check(plexus::check_by_throwing(&check_params))
      .build();
}

namespace {

// Opens `source` as a live sensor into `device`, with its depth stream created in `depth` in
// `mode` (1 mm or 100 um formats only); `mode_text` is the parameter as written.
void open_live_depth(openni::Device& device, openni::VideoStream& depth,
                     const std::string& source, const DepthMode& mode,
                     const std::string& mode_text) {
  if (device.open(source.c_str()) != openni::STATUS_OK)
    throw plexus::ParamError("uri", "openni2: cannot open '" + source + "': " +
                                        openni_error());
  if (!device.hasSensor(openni::SENSOR_DEPTH))
    throw plexus::ParamError("uri", "openni2: '" + source + "' has no depth stream");
  if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK)
    throw plexus::Error("openni2: cannot create the depth stream of '" + source +
                        "': " + openni_error());
  const openni::Array<openni::VideoMode>& modes = depth.getSensorInfo().getSupportedVideoModes();
  const openni::VideoMode* chosen = nullptr;
  std::string available;
  for (int i = 0; i < modes.getSize(); ++i) {
    const openni::VideoMode& m = modes[i];
    if (!is_depth_format(m.getPixelFormat())) continue;
    available += (available.empty() ? "" : ", ") + describe_mode(m);
    if (m.getResolutionX() == mode.width && m.getResolutionY() == mode.height &&
        m.getFps() == mode.fps && chosen == nullptr)
      chosen = &m;
  }
  if (chosen == nullptr)
    throw plexus::ParamError("depth_mode", "device '" + source + "' has no depth mode " +
                                               mode_text + " in millimetres; it has: " +
                                               available);
  if (!same_mode(depth.getVideoMode(), *chosen) &&
      depth.setVideoMode(*chosen) != openni::STATUS_OK)
    throw plexus::Error("openni2: cannot set depth mode " + describe_mode(*chosen) + " on '" +
                        source + "': " + openni_error());
}

// Creates the live sensor's colour stream in `color` when it has one: the RGB888 mode at the
// depth mode's resolution and rate if listed, else the first RGB888 mode. False when there is
// no such stream, which is not an error.
bool open_live_color(openni::Device& device, openni::VideoStream& color,
                     const DepthMode& mode) {
  if (!device.hasSensor(openni::SENSOR_COLOR) ||
      color.create(device, openni::SENSOR_COLOR) != openni::STATUS_OK)
    return false;
  const openni::Array<openni::VideoMode>& modes = color.getSensorInfo().getSupportedVideoModes();
  const openni::VideoMode* chosen = nullptr;
  for (int i = 0; i < modes.getSize(); ++i) {
    const openni::VideoMode& m = modes[i];
    if (m.getPixelFormat() != openni::PIXEL_FORMAT_RGB888) continue;
    if (chosen == nullptr || (m.getResolutionX() == mode.width &&
                              m.getResolutionY() == mode.height && m.getFps() == mode.fps))
      chosen = &m;
  }
  if (chosen == nullptr ||
      (!same_mode(color.getVideoMode(), *chosen) &&
       color.setVideoMode(*chosen) != openni::STATUS_OK)) {
    color.destroy();
    return false;
  }
  return true;
}

}  // namespace

void OpenNI2Source::configure(const plexus::Params& params) {
  close();
  const std::string uri = params.string("uri");
  const bool from_file = params.has("file");  // not with `uri`: check_params
  const DepthMode mode = parse_depth_mode(params.string("depth_mode"));
  const std::optional<plexus::PinholeIntrinsics> calibrated = calibrated_intrinsics(params);

  // Validation has seen `file` as a regular file.
  const std::string path = from_file ? params.path("file").string() : std::string();

  auto dev = std::make_unique<Device>();
  if (from_file) {
    dev->source = path;
    dev->file = std::make_unique<PlayedFile>(path);
    if ((dev->depth = dev->file->add_stream(openni::SENSOR_DEPTH)) == nullptr)
      throw plexus::ParamError("file", "recording '" + path + "' has no depth stream");
    dev->depth_frames_total = dev->file->frame_count(*dev->depth);
    if (dev->depth_frames_total <= 0)
      throw plexus::ParamError("file", "recording '" + path + "' holds no depth frames");
    if (params.boolean("color") &&
        (dev->color = dev->file->add_stream(openni::SENSOR_COLOR)) != nullptr)
      dev->color_frames_total = dev->file->frame_count(*dev->color);
  } else {
    ensure_openni_initialized();
    if (uri.empty()) {
      const std::vector<std::string> uris = attached_device_uris();
      if (uris.empty())
        throw plexus::ParamError("uri",
                                 "no OpenNI2 device found; give `file` to play a recording");
      dev->source = uris.front();
    } else {
      dev->source = uri;
    }
    open_live_depth(dev->live, dev->live_depth, dev->source, mode, params.string("depth_mode"));
    dev->depth = &dev->live_depth;
    if (params.boolean("color") && open_live_color(dev->live, dev->live_color, mode))
      dev->color = &dev->live_color;
  }

  dev->calibrated = calibrated;
  dev->frame_timeout = params.real("frame_timeout");
  dev->depth_fov = field_of_view(*dev->depth);
  if (!dev->calibrated && !dev->depth_fov.valid())
    throw plexus::ParamError("fx", "the depth stream of '" + dev->source +
                                       "' reports no field of view: give its intrinsics fx, "
                                       "fy, cx, cy");
  if (dev->color != nullptr) dev->color_fov = field_of_view(*dev->color);

  if (dev->depth->start() != openni::STATUS_OK)
    throw plexus::Error("openni2: cannot start the depth stream of '" + dev->source +
                        "': " + openni_error());
  if (dev->color != nullptr && dev->color->start() != openni::STATUS_OK)
    throw plexus::Error("openni2: cannot start the colour stream of '" + dev->source +
                        "': " + openni_error());
  device_ = std::move(dev);
}

void OpenNI2Source::process(plexus::StageContext& ctx) {
  if (!device_) throw plexus::Error("openni2: process() after finish()");
  Device& dev = *device_;
  if (dev.recording() && (dev.depth_frames_read >= dev.depth_frames_total || dev.stalled)) {
    // Closed here, on the tick after the last frame, rather than in finish(): the player thread
    // spins after a file's end, and closing takes PlayedFile's 50 ms pause, which would
    // otherwise land on the last frame.
    dev.close();
    ctx.end_of_stream();
    return;
  }

  openni::VideoFrameRef frame;
  dev.read(*dev.depth, frame, ++dev.depth_frames_read, dev.depth_frames_total);
  plexus::DepthImage depth;
  depth.depth = cv::Mat(frame.getHeight(), frame.getWidth(), CV_16UC1,
                        const_cast<void*>(frame.getData()),
                        static_cast<std::size_t>(frame.getStrideInBytes()))
                    .clone();
  depth.depth_scale = depth_units_per_metre(frame.getVideoMode().getPixelFormat());
  depth.intrinsics = dev.depth_intrinsics(frame.getWidth(), frame.getHeight());
  const int depth_width = frame.getWidth(), depth_height = frame.getHeight();
  depth.stamp = static_cast<double>(frame.getTimestamp()) * 1e-6;
  ctx.set_stamp(depth.stamp);
  frame.release();
  ctx.output("depth", std::move(depth));

  if (dev.color != nullptr && (!dev.recording() || dev.color_frames_read < dev.color_frames_total)) {
    openni::VideoFrameRef cframe;
    dev.read(*dev.color, cframe, ++dev.color_frames_read, dev.color_frames_total);
    plexus::ColorImage color;
    const cv::Mat rgb(cframe.getHeight(), cframe.getWidth(), CV_8UC3,
                      const_cast<void*>(cframe.getData()),
                      static_cast<std::size_t>(cframe.getStrideInBytes()));
    cv::cvtColor(rgb, color.image, cv::COLOR_RGB2BGR);
    color.intrinsics =
        dev.color_intrinsics(cframe.getWidth(), cframe.getHeight(), depth_width, depth_height);
    color.stamp = static_cast<double>(cframe.getTimestamp()) * 1e-6;
    cframe.release();
    ctx.output("color", std::move(color));
    ++dev.color_frames_sent;
  }
  ctx.results().count("frames");
}

void OpenNI2Source::finish(plexus::Results& results) {
  if (device_) results.set("color_frames", static_cast<double>(device_->color_frames_sent));
  close();
}

namespace {

plexus::PluginManifest manifest() {
  plexus::PluginManifest m("openni2");
  m.stage<OpenNI2Source>();
  return m;
}

}  // namespace
}  // namespace plexus::sources

PLEXUS_PLUGIN(plexus::sources::manifest)
