// The studio window: GLFW + Dear ImGui around the 3D renderer. The session runs on its own thread
// (LiveSession); this thread only copies the latest Scene and draws it, so the window stays
// responsive whatever the stack does.
#include "commands.hpp"
#include "live_session.hpp"
#include "stream.hpp"

#include "hs/params/yaml.hpp"
#include "hs/viz/renderer.hpp"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_stdlib.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <deque>
#include <map>
#include <numeric>

namespace hs::app {

namespace {

// ---- the parameter panel, generated from the registry ------------------------------------------

class ParamPanel {
 public:
  ParamPanel(const ParamRegistry& registry, Params params) : registry_(registry), edit_(std::move(params)) {}

  const Params& params() const { return edit_; }
  /// Sets one value by name (the panel's commit path, also used by the smoke test).
  bool commit(const std::string& name, const ParamValue& value) {
    try {
      registry_.set(edit_, name, value);
      error_.clear();
      changed_ = true;
      return true;
    } catch (const InputError& e) {
      error_ = e.what();
      return false;
    }
  }
  /// True once after an edit was committed.
  bool take_change() { return std::exchange(changed_, false); }
  void replace(const Params& p) {
    edit_ = p;
    changed_ = true;
  }
  /// Follows an edit that already reached the session (an operator's over MQTT): no new change.
  void follow(const Params& p) { edit_ = p; }

  void draw() {
    ImGui::InputTextWithHint("##search", "search parameters", &filter_);
    ImGui::SameLine();
    ImGui::Checkbox("changed only", &changed_only_);
    ImGui::SameLine();
    ImGui::Checkbox("live only", &live_only_);
    ImGui::InputText("file", &file_);
    if (ImGui::Button("Load YAML")) {
      try {
        replace(load_params_file(file_, registry_, edit_));
        error_.clear();
        status_ = "loaded " + file_;
      } catch (const InputError& e) {
        error_ = e.what();
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("Save YAML")) {
      try {
        save_params_file(file_, edit_, registry_);
        status_ = "saved " + file_;
        error_.clear();
      } catch (const std::exception& e) {
        error_ = e.what();
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("Reset all")) replace(Params{});
    const auto diff = registry_.diff(Params{}, edit_);
    ImGui::SameLine();
    ImGui::TextDisabled("%zu differ from the defaults", diff.size());
    if (!status_.empty()) ImGui::TextColored(ImVec4(0.6f, 0.9f, 0.6f, 1), "%s", status_.c_str());
    if (!error_.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1), "%s", error_.c_str());
    ImGui::Separator();
    ImGui::BeginChild("params", ImVec2(0, 0), false);
    const Params defaults;
    std::string group;
    for (const ParamSpec& s : registry_.specs()) {
      if (!filter_.empty() && s.name.find(filter_) == std::string::npos && s.doc.find(filter_) == std::string::npos)
        continue;
      const ParamValue value = registry_.get(edit_, s.name);
      const bool is_default = value == s.default_value;
      if (changed_only_ && is_default) continue;
      if (live_only_ && !s.live) continue;
      const std::string g = s.name.substr(0, s.name.rfind('.'));
      if (g != group) {
        ImGui::TextColored(ImVec4(0.55f, 0.75f, 1.0f, 1), "%s", g.c_str());
        group = g;
      }
      ImGui::PushID(s.name.c_str());
      widget(s, value);
      if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("%s\n%s\nexpected %s\ndefault %s%s", s.name.c_str(), s.doc.c_str(), s.expected_form().c_str(),
                          format_value(s.default_value).c_str(), s.live ? "\nlive: applied at the next tick" : "\napplies when the scenario restarts");
      }
      ImGui::SameLine();
      ImGui::BeginDisabled(is_default);
      if (ImGui::SmallButton("reset")) commit(s.name, s.default_value);
      ImGui::EndDisabled();
      ImGui::SameLine();
      ImGui::TextDisabled("%s%s", s.unit.c_str(), s.live ? "" : " (restart)");
      ImGui::PopID();
    }
    ImGui::EndChild();
  }

 private:
  void widget(const ParamSpec& s, const ParamValue& value) {
    const std::string label = s.name.substr(s.name.rfind('.') + 1);
    ImGui::SetNextItemWidth(170);
    switch (s.type) {
      case ParamType::kBool: {
        bool b = std::get<bool>(value);
        if (ImGui::Checkbox(label.c_str(), &b)) commit(s.name, b);
        break;
      }
      case ParamType::kInt: {
        int i = static_cast<int>(std::get<std::int64_t>(value));
        ImGui::InputInt(label.c_str(), &i, 0, 0);
        if (ImGui::IsItemDeactivatedAfterEdit()) commit(s.name, static_cast<std::int64_t>(i));
        break;
      }
      case ParamType::kDouble: {
        double d = std::get<double>(value);
        ImGui::InputDouble(label.c_str(), &d, 0, 0, "%.6g");
        if (ImGui::IsItemDeactivatedAfterEdit()) commit(s.name, d);
        break;
      }
      case ParamType::kVec3: {
        Vec3 v = std::get<Vec3>(value);
        ImGui::InputScalarN(label.c_str(), ImGuiDataType_Double, v.data(), 3, nullptr, nullptr, "%.4g");
        if (ImGui::IsItemDeactivatedAfterEdit()) commit(s.name, v);
        break;
      }
      case ParamType::kChoice: {
        const std::string& current = std::get<std::string>(value);
        if (ImGui::BeginCombo(label.c_str(), current.c_str())) {
          for (const auto& c : s.choices)
            if (ImGui::Selectable(c.c_str(), c == current)) commit(s.name, c);
          ImGui::EndCombo();
        }
        break;
      }
      case ParamType::kString: {
        std::string text = std::get<std::string>(value);
        ImGui::InputText(label.c_str(), &text);
        if (ImGui::IsItemDeactivatedAfterEdit()) commit(s.name, text);
        break;
      }
      case ParamType::kStringList: {
        std::string joined;
        for (const auto& x : std::get<std::vector<std::string>>(value)) joined += (joined.empty() ? "" : ", ") + x;
        ImGui::InputText(label.c_str(), &joined);
        if (ImGui::IsItemDeactivatedAfterEdit()) {
          std::vector<std::string> list;
          std::string item;
          for (char c : joined + ",") {
            if (c == ',') {
              const auto b = item.find_first_not_of(' '), e = item.find_last_not_of(' ');
              if (b != std::string::npos) list.push_back(item.substr(b, e - b + 1));
              item.clear();
            } else {
              item += c;
            }
          }
          commit(s.name, list);
        }
        break;
      }
    }
  }

  const ParamRegistry& registry_;
  Params edit_;
  std::string filter_, file_ = "session.yaml", error_, status_;
  bool changed_only_ = false, live_only_ = false, changed_ = false;
};

// ---- the window ----------------------------------------------------------------------------------

// The last 10 s of every plotted quantity: the wrist forces and the Scene's signals.
struct History {
  struct Series {
    std::deque<float> values;
    std::optional<float> threshold;
  };
  std::deque<float> t;
  std::map<std::string, Series> series;
  void add(const Scene& s) {
    if (!t.empty() && s.time <= t.back()) return;
    t.push_back(static_cast<float>(s.time));
    const auto put = [&](const std::string& name, double v, std::optional<double> threshold) {
      Series& x = series[name];
      while (x.values.size() + 1 < t.size()) x.values.push_back(x.values.empty() ? 0.0f : x.values.back());
      x.values.push_back(static_cast<float>(v));
      if (threshold) x.threshold = static_cast<float>(*threshold);
    };
    put("wrist force |F| right [N]", s.wrenches[0].valid ? s.wrenches[0].force.norm() : 0.0, std::nullopt);
    put("wrist force |F| left [N]", s.wrenches[1].valid ? s.wrenches[1].force.norm() : 0.0, std::nullopt);
    for (const auto& sig : s.signals) put(sig.name, sig.value, sig.threshold);
    while (!t.empty() && t.back() - t.front() > 10.0f) {
      t.pop_front();
      for (auto& [name, x] : series)
        if (x.values.size() > t.size()) x.values.pop_front();
    }
  }
  void clear() {
    t.clear();
    series.clear();
  }
};

// A line plot with its threshold as a horizontal red line.
void plot(const std::string& label, const History::Series& s) {
  std::vector<float> v(s.values.begin(), s.values.end());
  float lo = 0.0f, hi = 1e-3f;
  for (float x : v) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  if (s.threshold) hi = std::max(hi, *s.threshold * 1.2f);
  hi *= 1.1f;
  ImGui::Text("%s", label.c_str());
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const ImVec2 size(ImGui::GetContentRegionAvail().x, 60);
  ImGui::PlotLines(("##" + label).c_str(), v.data(), static_cast<int>(v.size()), 0, nullptr, lo, hi, size);
  if (s.threshold) {
    const float y = at.y + size.y * (1.0f - (*s.threshold - lo) / (hi - lo));
    ImGui::GetWindowDrawList()->AddLine(ImVec2(at.x, y), ImVec2(at.x + size.x, y), IM_COL32(240, 70, 60, 255), 1.5f);
  }
}

bool image_has_content(const viz::Image& img) {
  // not blank: the pixels vary
  double sum = 0, sum2 = 0;
  const std::size_t n = img.rgba.size() / 4;
  for (std::size_t i = 0; i < n; ++i) {
    const double g = img.rgba[4 * i] + img.rgba[4 * i + 1] + img.rgba[4 * i + 2];
    sum += g;
    sum2 += g * g;
  }
  const double mean = sum / static_cast<double>(n);
  return n > 0 && sum2 / static_cast<double>(n) - mean * mean > 100.0;
}

}  // namespace

int gui(const Context& ctx, const GuiArgs& args) {
  if (!glfwInit()) {
    std::fprintf(stderr, "gui: no display (GLFW cannot start): use a desktop session, `xvfb-run`, or the headless "
                         "commands (sim, snapshot)\n");
    return kNoDisplay;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_SAMPLES, 4);
  GLFWwindow* window = glfwCreateWindow(args.width, args.height, "handover-studio", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    std::fprintf(stderr, "gui: cannot open an OpenGL 3.3 window on this display\n");
    return kNoDisplay;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(args.vsync ? 1 : 0);

  const RobotModel model = load_robot(ctx);
  const auto task_files = task_scenarios(ctx.resolve("config/scenarios"));
  std::vector<Scenario> tasks;
  for (const auto& f : task_files) tasks.push_back(load_scenario(f));
  Scenario scenario = load_scenario(ctx.resolve(args.scenario));
  std::uint64_t seed = args.seed ? *args.seed : static_cast<std::uint64_t>(scenario.seed);

  int exit_code = kOk;
  {
    viz::Renderer renderer(model, ctx.params.model.frames,
                           reinterpret_cast<viz::GetProcAddress>(glfwGetProcAddress));
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no hidden state between runs
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330");

    ChosenSource chosen = choose_source(ctx, model, scenario, seed, args.recording, args.robot);
    const std::string source_label = chosen.label;
    LiveSession live(model, ctx.params, std::move(chosen.source), ctx.resolve(ctx.params.motion.bt.directory));
    if (!args.record.empty()) live.start_recording(args.record);
    ParamPanel panel(ctx.registry, live.initial_params());
    float seek_to = 0.0f;
    // with a broker: the same stream as `serve` (headsets, tools, the operator's edits and commands)
    std::unique_ptr<Stream> stream;
    if (!args.mqtt_url.empty()) {
      stream = std::make_unique<Stream>(ctx, model,
                                        StreamOptions{.mqtt_url = args.mqtt_url,
                                                      .mqtt_config = args.mqtt_config,
                                                      .site = args.site,
                                                      .robot_id = args.robot_id,
                                                      .http_port = args.http_port,
                                                      .who = "gui"},
                                        live.initial_params(), source_label);
      stream->start(live);
      std::printf("gui: streaming to %s on %s/\n", stream->settings().server_uri().c_str(), stream->topics().root().c_str());
    }
    viz::Orbit orbit;
    viz::RenderOptions options;
    viz::CameraPreset preset = viz::CameraPreset::kOperator;
    History history;
    std::string status;
    int task_index = std::max(0, scenario.task - 1);
    int persona = static_cast<int>(scenario.persona);
    std::vector<double> frame_ms;
    double last_x = 0, last_y = 0;
    bool dragging = false;
    int pending_revision = 0;
    bool smoke_set = false;

    const auto save_screenshot = [&](const std::filesystem::path& file) -> bool {
      int w = 0, h = 0;
      glfwGetFramebufferSize(window, &w, &h);
      const viz::Image img = renderer.read_framebuffer(w, h);
      viz::write_png(file, img);
      status = "screenshot: " + file.string();
      return image_has_content(img);
    };

    for (long frame = 0; !glfwWindowShouldClose(window); ++frame) {
      const auto frame_start = std::chrono::steady_clock::now();
      glfwPollEvents();
      if (args.frames > 0 && frame >= args.frames) break;

      // the smoke test changes parameters through the panel half way
      if (!smoke_set && args.frames > 0 && frame >= args.frames / 2 && !args.set.empty()) {
        for (const auto& [name, value] : args.set) {
          const ParamSpec* spec = ctx.registry.find(name);
          if (!spec) {
            std::fprintf(stderr, "gui: --set: %s\n", ctx.registry.unknown_message(name).c_str());
            exit_code = kBadInput;
            continue;
          }
          ParamValue v = value;
          if (spec->type == ParamType::kDouble) v = std::stod(value);
          if (!panel.commit(name, v)) exit_code = kBadInput;
        }
        smoke_set = true;
      }
      if (panel.take_change()) {
        pending_revision = live.set_params(panel.params());
        if (stream) stream->local_edit(panel.params(), pending_revision);
      }
      if (stream) {
        if (const auto edited = stream->step(live)) panel.follow(*edited);
      }

      const ScenePtr scene = live.scene();
      history.add(*scene);

      int fb_w = 0, fb_h = 0;
      glfwGetFramebufferSize(window, &fb_w, &fb_h);
      ImGuiIO& io = ImGui::GetIO();
      // camera: drag to orbit, right-drag to pan, wheel to zoom
      double mx = 0, my = 0;
      glfwGetCursorPos(window, &mx, &my);
      if (!io.WantCaptureMouse) {
        const bool left = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
        const bool right = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
        if ((left || right) && dragging) {
          const double dx = mx - last_x, dy = my - last_y;
          if (left) {
            orbit.yaw -= 0.006 * dx;
            orbit.pitch = std::clamp(orbit.pitch + 0.006 * dy, -0.2, 1.5);
          } else {
            const Vec3 right_dir(-std::sin(orbit.yaw), std::cos(orbit.yaw), 0.0);
            orbit.target += (-dx * right_dir + dy * Vec3::UnitZ()) * 0.002 * orbit.distance;
          }
          preset = viz::CameraPreset::kOperator;
        }
        dragging = left || right;
        if (io.MouseWheel != 0.0f) orbit.distance = std::clamp(orbit.distance * std::pow(0.9, io.MouseWheel), 0.5, 15.0);
      }
      last_x = mx;
      last_y = my;

      const viz::CameraView view = viz::preset_view(preset, *scene, orbit, renderer.robot_eye(*scene));
      renderer.render(*scene, view, fb_w, fb_h, options);

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();

      // source panel
      ImGui::SetNextWindowPos(ImVec2(10, 70), ImGuiCond_FirstUseEver);
      ImGui::SetNextWindowSize(ImVec2(330, 300), ImGuiCond_FirstUseEver);
      ImGui::Begin("Source");
      ImGui::Text("%s", scene->source.c_str());
      ImGui::Text("t = %.2f s   tick %.2f ms   %s", scene->time, live.tick_ms(), live.paused() ? "paused" : "running");
      if (stream) {
        const mr::BridgeStats st = stream->stats();
        ImGui::TextColored(st.connected ? ImVec4(0.4f, 0.9f, 0.4f, 1) : ImVec4(0.95f, 0.4f, 0.3f, 1), "MQTT %s %s: %ld state sent",
                           stream->settings().server_uri().c_str(), st.connected ? "connected" : "NOT CONNECTED", st.state_sent);
      }
      if (live.replaying()) {
        // the transport of a recording: play / pause, step, seek, loop (speed below)
        const auto [begin, end] = live.replay_span();
        if (ImGui::Button(live.paused() ? "Play" : "Pause")) live.set_paused(!live.paused());
        ImGui::SameLine();
        if (ImGui::Button("Step") && live.paused()) live.step();
        ImGui::SameLine();
        bool loop = live.loop();
        if (ImGui::Checkbox("loop", &loop)) live.set_loop(loop);
        ImGui::SliderFloat("time", &seek_to, static_cast<float>(begin), static_cast<float>(end), "%.2f s");
        if (ImGui::IsItemDeactivatedAfterEdit()) {
          live.seek(seek_to);  // on release: a seek replays the stack up to there
          history.clear();
        } else if (!ImGui::IsItemActive() && !live.seeking()) {
          seek_to = static_cast<float>(scene->time);  // the slider follows the replay while not dragged
        }
        if (live.seeking()) ImGui::TextColored(ImVec4(0.95f, 0.8f, 0.3f, 1), "seeking (the stack replays up to %.2f s)", seek_to);
      } else if (args.robot) {
        ImGui::TextColored(ImVec4(0.95f, 0.8f, 0.3f, 1), "LIVE ROBOT: the e-stop holds every joint");
      } else {
        std::vector<const char*> names;
        for (const auto& t : tasks) names.push_back(t.name.c_str());
        if (!names.empty()) ImGui::Combo("task", &task_index, names.data(), static_cast<int>(names.size()));
        const char* personas[] = {"naive", "semi", "expert", "mix"};
        ImGui::Combo("persona", &persona, personas, 4);
        int seed_i = static_cast<int>(seed);
        if (ImGui::InputInt("seed", &seed_i)) seed = static_cast<std::uint64_t>(std::max(0, seed_i));
        if (ImGui::Button("Start")) {
          if (!tasks.empty()) scenario = tasks[static_cast<std::size_t>(task_index)];
          scenario.persona = static_cast<PersonaChoice>(persona);
          live.restart(scenario, seed);
          if (stream) stream->set_source("sim:" + scenario.name);
          history.clear();
        }
        ImGui::SameLine();
        if (ImGui::Button(live.paused() ? "Resume" : "Stop")) live.set_paused(!live.paused());
      }
      if (!live.replaying()) ImGui::SameLine();
      // the operator's remote, through the behaviour: the trigger starts a handover, reaches now,
      // triggers the transfer or retries a stuck retreat; the e-stop holds every joint and keeps
      // the grasp until it is released
      if (ImGui::Button("Trigger")) live.press({.start = true});
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("operator trigger: start the handover / reach now / transfer now / retry the retreat");
      ImGui::SameLine();
      const bool stopped = scene->phase == "stopped";
      ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.75f, 0.12f, 0.12f, 1));
      if (ImGui::Button(stopped ? "Release E-STOP" : "EMERGENCY STOP")) {
        if (stopped) live.press({.release = true});
        else live.press({.emergency_stop = true});
      }
      ImGui::PopStyleColor();
      float speed = static_cast<float>(live.speed());
      if (ImGui::SliderFloat("speed", &speed, 0.1f, 4.0f, "%.1fx")) live.set_speed(speed);
      // record everything the session consumes, sends and decides (docs/recording.md)
      const std::filesystem::path recording_file = live.recording_file();
      if (recording_file.empty()) {
        if (ImGui::Button("Record")) {
          const auto stamp = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
          char name[64];
          std::strftime(name, sizeof name, "handover_%Y%m%d_%H%M%S.bag", std::localtime(&stamp));
          live.start_recording(name);
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("record to a ROS 1 bag in the working folder");
      } else {
        ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.75f, 0.12f, 0.12f, 1));
        if (ImGui::Button("Stop recording")) live.stop_recording();
        ImGui::PopStyleColor();
        ImGui::SameLine();
        ImGui::TextColored(ImVec4(0.95f, 0.4f, 0.3f, 1), "REC %s", recording_file.filename().string().c_str());
      }
      ImGui::Separator();
      ImGui::Text("view");
      for (int p = 0; p < 5; ++p) {
        if (p) ImGui::SameLine();
        if (ImGui::RadioButton(std::string(viz::kCameraPresetNames[p]).c_str(), preset == static_cast<viz::CameraPreset>(p)))
          preset = static_cast<viz::CameraPreset>(p);
      }
      ImGui::Checkbox("cloud", &options.show_cloud);
      ImGui::SameLine();
      ImGui::Checkbox("robot", &options.show_robot);
      ImGui::SameLine();
      ImGui::Checkbox("person", &options.show_person);
      ImGui::SameLine();
      ImGui::Checkbox("labels", &options.show_labels);
      ImGui::SliderFloat("point size", &options.point_size, 1.0f, 6.0f, "%.0f px");
      if (ImGui::Button("Screenshot")) {
        char name[64];
        std::snprintf(name, sizeof name, "handover-studio-%.0f.png", scene->time * 1000.0);
        save_screenshot(name);
      }
      if (!status.empty()) ImGui::TextDisabled("%s", status.c_str());
      ImGui::End();

      // timeline
      ImGui::SetNextWindowPos(ImVec2(10, 380), ImGuiCond_FirstUseEver);
      ImGui::SetNextWindowSize(ImVec2(330, 220), ImGuiCond_FirstUseEver);
      ImGui::Begin("Timeline");
      ImGui::Text("phase: %s", scene->phase.c_str());
      ImGui::Separator();
      for (auto it = scene->phase_history.rbegin(); it != scene->phase_history.rend(); ++it)
        ImGui::Text("%7.2f s  %s%s%s", it->t, it->to.c_str(), it->cause.empty() ? "" : "  <- ", it->cause.c_str());
      ImGui::End();

      // plots
      ImGui::SetNextWindowPos(ImVec2(static_cast<float>(fb_w) - 360, 10), ImGuiCond_FirstUseEver);
      ImGui::SetNextWindowSize(ImVec2(350, 200), ImGuiCond_FirstUseEver);
      ImGui::Begin("Plots");
      ImGui::TextDisabled("last 10 s; thresholds in red");
      for (const auto& [name, series] : history.series) plot(name, series);
      ImGui::End();

      // parameters
      ImGui::SetNextWindowPos(ImVec2(static_cast<float>(fb_w) - 470, 220), ImGuiCond_FirstUseEver);
      ImGui::SetNextWindowSize(ImVec2(460, static_cast<float>(fb_h) - 230), ImGuiCond_FirstUseEver);
      ImGui::Begin("Parameters");
      ImGui::TextDisabled("revision %d applied (%d edited)", live.applied_revision(), pending_revision);
      panel.draw();
      ImGui::End();

      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (args.frames > 0 && frame == args.frames - 1 && !args.screenshot.empty()) {
        if (!save_screenshot(args.screenshot)) {
          std::fprintf(stderr, "gui: the screenshot is blank\n");
          exit_code = kFailed;
        }
      }
      glfwSwapBuffers(window);
      frame_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_start).count());
    }

    if (args.frames > 0) {
      // the smoke test's own checks: the parameter edit reached the running session
      for (int wait = 0; wait < 100 && live.applied_revision() < pending_revision; ++wait)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!args.set.empty() && live.applied_revision() < pending_revision) {
        std::fprintf(stderr, "gui: parameter revision %d never reached the session\n", pending_revision);
        exit_code = kFailed;
      }
      std::vector<double> sorted(frame_ms.begin() + std::min<std::size_t>(5, frame_ms.size()), frame_ms.end());
      std::sort(sorted.begin(), sorted.end());
      if (!sorted.empty()) {
        const double mean = std::accumulate(sorted.begin(), sorted.end(), 0.0) / static_cast<double>(sorted.size());
        std::printf("gui: %zu frames at %dx%d: mean %.2f ms, median %.2f ms, p95 %.2f ms (%s); parameter revision %d\n",
                    frame_ms.size(), args.width, args.height, mean, sorted[sorted.size() / 2],
                    sorted[std::min(sorted.size() - 1, sorted.size() * 95 / 100)], renderer.gl_description().c_str(),
                    live.applied_revision());
      }
    }
    if (stream) {
      stream->stop();
      std::printf("gui: stream done: %s\n", stream->summary().c_str());
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return exit_code;
}

}  // namespace hs::app
