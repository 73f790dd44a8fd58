#include "viewer/panel.hpp"

#include "viewer/color_scale.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace luxgrid::viewer {
namespace {

ImU32 colour_u32(double t) {
  const auto c = viridis(t);
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], 1.0f));
}

const char* quantity_name(Quantity q) {
  switch (q) {
    case Quantity::direct: return "direct";
    case Quantity::indirect: return "indirect";
    case Quantity::total: break;
  }
  return "total";
}

// A horizontal colour bar with the scale's ticks underneath, as wide as the panel.
void draw_legend(const ViewerState& state) {
  const ColorScale& scale = state.draw.scale;
  ImGui::Text("Illuminance (%s), lx%s", quantity_name(state.draw.quantity), state.lock_scale ? " [locked]" : "");
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float label_half = ImGui::CalcTextSize(std::to_string(static_cast<long>(scale.max_lux)).c_str()).x * 0.5f + 2.0f;
  const float x0 = origin.x + label_half;
  const float width = ImGui::GetContentRegionAvail().x - 2.0f * label_half;
  const float bar_height = 16.0f;
  constexpr int k_segments = 64;
  for (int i = 0; i < k_segments; ++i) {
    const float a = x0 + width * static_cast<float>(i) / k_segments;
    const float b = x0 + width * static_cast<float>(i + 1) / k_segments;
    const ImU32 ca = colour_u32(static_cast<double>(i) / k_segments);
    const ImU32 cb = colour_u32(static_cast<double>(i + 1) / k_segments);
    draw->AddRectFilledMultiColor(ImVec2(a, origin.y), ImVec2(b + 0.5f, origin.y + bar_height), ca, cb, cb, ca);
  }
  draw->AddRect(ImVec2(x0, origin.y), ImVec2(x0 + width, origin.y + bar_height), IM_COL32(200, 200, 200, 255));
  const ImU32 text = ImGui::GetColorU32(ImGuiCol_Text);
  const float label_y = origin.y + bar_height + 4.0f;
  for (double tick : scale.ticks()) {
    const float x = x0 + width * static_cast<float>(scale.normalise(tick));
    draw->AddLine(ImVec2(x, origin.y + bar_height), ImVec2(x, origin.y + bar_height + 3.0f), text);
    char label[32];
    std::snprintf(label, sizeof label, "%.*f", scale.tick_decimals, tick);
    const float w = ImGui::CalcTextSize(label).x;
    draw->AddText(ImVec2(x - w * 0.5f, label_y), text, label);
  }
  ImGui::Dummy(ImVec2(width, bar_height + 4.0f + ImGui::GetTextLineHeight()));
}

void draw_display(ViewerState& state, PanelActions& actions) {
  RoomDrawSettings& d = state.draw;
  int q = static_cast<int>(d.quantity);
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.5f);
  ImGui::Combo("##shown", &q, "total\0direct\0indirect\0");
  d.quantity = static_cast<Quantity>(q);
  ImGui::SameLine();
  if (ImGui::Button("switch view")) actions.reset_camera = true;
  ImGui::Checkbox("working plane", &d.show_workplane);
  if (d.show_workplane) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1.0f);
    ImGui::SliderFloat("##opacity", &d.workplane_opacity, 0.1f, 1.0f, "%.2f");
  }
  ImGui::Checkbox("isolux lines", &d.contours);
  if (d.contours) {
    ImGui::SameLine();
    ImGui::Checkbox("auto step", &state.auto_contour_step);
    if (!state.auto_contour_step) {
      ImGui::SetNextItemWidth(-1.0f);
      double min_step = 0.1, max_step = 10000.0;
      ImGui::DragScalar("step lx", ImGuiDataType_Double, &d.contour_step_lux, 1.0f, &min_step, &max_step, "%.1f lx");
    }
  }
  ImGui::Checkbox("smooth", &d.smooth);
  ImGui::SameLine();
  ImGui::Checkbox("lock scale", &state.lock_scale);
}

void draw_luminaires(ViewerState& state, PanelActions& actions) {
  Scene& scene = state.scene;
  const float list_height = ImGui::GetTextLineHeightWithSpacing() * static_cast<float>(std::min<std::size_t>(scene.luminaires.size(), 5) + 0.5f);
  if (ImGui::BeginListBox("##luminaires", ImVec2(-1.0f, list_height))) {
    for (std::size_t i = 0; i < scene.luminaires.size(); ++i) {
      const LuminaireSpec& l = scene.luminaires[i];
      char label[256];
      std::snprintf(label, sizeof label, "%zu  %s  (%.2f, %.2f, %.2f)", i,
                    std::filesystem::path(l.photometry_path).stem().string().c_str(), l.position[0], l.position[1], l.position[2]);
      if (ImGui::Selectable(label, state.selected == static_cast<int>(i))) state.selected = static_cast<int>(i);
    }
    ImGui::EndListBox();
  }
  if (state.selected < 0 || state.selected >= static_cast<int>(scene.luminaires.size())) {
    ImGui::TextDisabled("click a marker or a line to select; drag a marker to move it");
    return;
  }
  LuminaireSpec& l = scene.luminaires[static_cast<std::size_t>(state.selected)];
  ImGui::PushItemWidth(-70.0f);
  Vec3 p = l.position;
  if (ImGui::DragScalarN("position m", ImGuiDataType_Double, p.data(), 3, 0.01f, nullptr, nullptr, "%.3f")) {
    l.position = clamp_luminaire_position(scene, p, l.position);
    actions.luminaires_changed = true;
  }
  if (ImGui::DragScalarN("rotation deg", ImGuiDataType_Double, l.rotation_deg.data(), 3, 0.5f, nullptr, nullptr, "%.1f")) {
    actions.luminaires_changed = true;
  }
  bool own_flux = l.flux_lm.has_value();
  if (ImGui::Checkbox("lamp flux", &own_flux)) {
    l.flux_lm = own_flux ? std::optional<double>(l.photometry && l.photometry->rated_lumens ? *l.photometry->rated_lumens : 1000.0)
                         : std::nullopt;
    actions.luminaires_changed = true;
  }
  if (l.flux_lm) {
    ImGui::SameLine();
    double flux = *l.flux_lm;
    const double min_flux = 1.0, max_flux = 1e6;
    ImGui::SetNextItemWidth(-70.0f);
    if (ImGui::DragScalar("lm", ImGuiDataType_Double, &flux, 10.0f, &min_flux, &max_flux, "%.0f")) {
      l.flux_lm = flux;
      actions.luminaires_changed = true;
    }
  } else {
    ImGui::SameLine();
    ImGui::TextDisabled("(the file's rated lumens)");
  }
  const double min_mult = 0.01, max_mult = 100.0;
  if (ImGui::DragScalar("multiplier", ImGuiDataType_Double, &l.multiplier, 0.01f, &min_mult, &max_mult, "%.3f")) {
    actions.luminaires_changed = true;
  }
  ImGui::PopItemWidth();
}

void draw_timings(const ViewerState& state) {
  if (!state.results) return;
  const StageTimings& t = state.results->timing;
  if (ImGui::BeginTable("timings", 2, ImGuiTableFlags_SizingStretchProp)) {
    const auto row = [](const char* name, double ms) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(name);
      ImGui::TableNextColumn();
      ImGui::Text("%8.2f ms", ms);
    };
    row("luminaire upload", t.upload_ms);
    row("direct kernel", t.direct_kernel_ms);
    row("reduction", t.reduction_ms);
    row("solve", t.solve_ms);
    if (t.indirect_ms > 0.0) row("indirect gather", t.indirect_ms);
    if (t.sensors_ms > 0.0) row("sensors", t.sensors_ms);
    row("readback", t.readback_ms);
    row("engine total", t.total_ms);
    row("update (worker wall)", state.timings.wall_ms);
    row("texture upload (GL)", state.timings.upload_ms);
    ImGui::EndTable();
  }
}

void draw_basic_method(const ViewerState& state) {
  if (!state.results) return;
  const Results& r = *state.results;
  ImGui::Text("indirect: %s", r.indirect_mode.c_str());
  // F: direct flux, Phi: total flux, IE: indirect illuminance (CIE 52 / paper notation).
  if (ImGui::BeginTable("basic", 4, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchProp)) {
    for (const char* h : {"surface", "F lm", "Phi lm", "IE lx"}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (Surface s : k_all_surfaces) {
      const SurfaceResult& v = r.surface(s);
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(std::string(surface_name(s)).c_str());
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("area %.2f m2, direct %.1f lx, mean %.1f lx", v.area_m2, v.direct_lux, v.mean_lux);
      ImGui::TableNextColumn();
      ImGui::Text("%.0f", v.direct_flux_lm);
      ImGui::TableNextColumn();
      ImGui::Text("%.0f", v.total_flux_lm);
      ImGui::TableNextColumn();
      ImGui::Text("%.1f", v.indirect_lux);
    }
    ImGui::EndTable();
  }
  const WorkplaneMetrics& w = r.workplane;
  ImGui::Text("workplane: E mean %.1f lx", w.mean_lux);
  ImGui::Text("U0 %.3f  min %.1f  max %.1f lx", w.uniformity_u0, w.min_lux, w.max_lux);
  ImGui::Text("utilance %.3f", r.utilance);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%d luminaires, %.0f lm", r.luminaire_count, r.luminaire_lumens);
}

// EN 12464-1: the selected observer's UGR, the areas' figures and the compliance table, live
// with every update (the engine evaluates them with the texels).
void draw_design_checks(ViewerState& state) {
  if (!state.results) return;
  const Results& r = *state.results;
  if (!r.observers.empty()) {
    state.selected_observer = std::clamp(state.selected_observer, 0, static_cast<int>(r.observers.size()) - 1);
    const ObserverResult& o = r.observers[static_cast<std::size_t>(state.selected_observer)];
    ImGui::SetNextItemWidth(-1.0f);
    if (ImGui::BeginCombo("##observer", o.name.c_str())) {
      for (std::size_t i = 0; i < r.observers.size(); ++i)
        if (ImGui::Selectable(r.observers[i].name.c_str(), static_cast<int>(i) == state.selected_observer))
          state.selected_observer = static_cast<int>(i);
      ImGui::EndCombo();
    }
    if (o.ugr) {
      ImGui::Text("UGR %.1f at %.0f deg%s", *o.ugr, o.azimuth_deg, o.all_azimuths ? " (worst of 24)" : "");
    } else {
      ImGui::Text("UGR: %s", o.terms.empty() ? "no luminaire in view" : "unbounded (Lb = 0)");
    }
    ImGui::TextDisabled("Lb %.1f cd/m2, %zu luminaires in view", o.background_cd_m2, o.terms.size());
    for (const std::string& w : o.warnings) ImGui::TextWrapped("%s", w.c_str());
  }
  if (!r.areas.empty() && ImGui::BeginTable("areas", 5, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchProp)) {
    for (const char* h : {"area", "Em lx", "U0", "Ez lx", "Ez/Eh"}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (const AreaResult& a : r.areas) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(a.name.c_str());
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%zu points (%d x %d, p %.2f m) at %.2f m; Emin %.1f lx", a.points.size(), a.nx, a.ny, a.spacing_m,
                          a.height, a.Emin);
      ImGui::TableNextColumn();
      ImGui::Text("%.1f", a.Em);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", a.U0);
      ImGui::TableNextColumn();
      ImGui::Text("%.1f", a.Ez);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", a.modelling);
    }
    ImGui::EndTable();
  }
  if (!r.compliance.empty() && ImGui::BeginTable("compliance", 4, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchProp)) {
    for (const char* h : {"item", "required", "achieved", ""}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (const ComplianceItem& c : r.compliance) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(c.item.c_str());
      if (!c.note.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", c.note.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%s %.4g", c.relation.c_str(), c.required);
      ImGui::TableNextColumn();
      if (c.achieved) ImGui::Text("%.4g", *c.achieved);
      else ImGui::TextUnformatted("-");
      ImGui::TableNextColumn();
      ImGui::TextColored(c.pass ? ImVec4(0.4f, 0.9f, 0.4f, 1.0f) : ImVec4(1.0f, 0.4f, 0.4f, 1.0f), "%s", c.pass ? "PASS" : "FAIL");
    }
    ImGui::EndTable();
  }
}

}  // namespace

PanelActions draw_panel(ViewerState& state, float x, float width, float height) {
  PanelActions actions;
  ImGui::SetNextWindowPos(ImVec2(x, 0.0f), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, height), ImGuiCond_Always);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                 ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoSavedSettings;
  ImGui::Begin("luxgrid", nullptr, flags);
  ImGui::Text("%s", state.scene.name.c_str());
  ImGui::SameLine();
  if (state.busy) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "computing...");
  else ImGui::TextDisabled("update %d: %.1f ms", state.updates, state.timings.wall_ms + state.timings.upload_ms);
  ImGui::TextDisabled("%s", state.device_name.c_str());
  if (!state.compute_error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.4f, 1.0f), "%s", state.compute_error.c_str());
  ImGui::Separator();
  draw_legend(state);
  if (ImGui::CollapsingHeader("Basic Method", ImGuiTreeNodeFlags_DefaultOpen)) draw_basic_method(state);
  if (state.results && (!state.results->observers.empty() || !state.results->areas.empty() || !state.results->compliance.empty()) &&
      ImGui::CollapsingHeader("EN 12464-1 checks", ImGuiTreeNodeFlags_DefaultOpen))
    draw_design_checks(state);
  if (ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) draw_display(state, actions);
  if (ImGui::CollapsingHeader("Luminaires", ImGuiTreeNodeFlags_DefaultOpen)) draw_luminaires(state, actions);
  if (ImGui::CollapsingHeader("Timings", ImGuiTreeNodeFlags_DefaultOpen)) draw_timings(state);
  if (ImGui::CollapsingHeader("Save scene")) {
    ImGui::SetNextItemWidth(-1.0f);
    ImGui::InputText("##save", &state.save_path);
    if (ImGui::Button("save")) actions.save = true;
    if (!state.save_message.empty()) ImGui::TextWrapped("%s", state.save_message.c_str());
  }
  ImGui::End();
  return actions;
}

}  // namespace luxgrid::viewer
