#include "render/gl/raster.h"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "render/gl/gl_context.h"

namespace pushbench::render {

namespace {

// ImGui keeps its current context in a global: every use of it takes this lock.
std::mutex& imgui_mutex() {
  static std::mutex m;
  return m;
}

ImU32 col32(draw::Rgba c) { return IM_COL32(c.r, c.g, c.b, c.a); }
ImVec2 v2(draw::Px p) { return ImVec2(static_cast<float>(p.x), static_cast<float>(p.y)); }

double signed_area(const std::vector<draw::Px>& p) {
  double a = 0.0;
  for (size_t i = 0, n = p.size(); i < n; ++i)
    a += p[i].x * p[(i + 1) % n].y - p[(i + 1) % n].x * p[i].y;
  return 0.5 * a;
}

bool is_convex(const std::vector<draw::Px>& p) {
  int sign = 0;
  for (size_t i = 0, n = p.size(); i < n; ++i) {
    const draw::Px a = p[i], b = p[(i + 1) % n], c = p[(i + 2) % n];
    const double z = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
    if (std::abs(z) < 1e-12) continue;
    const int s = z > 0 ? 1 : -1;
    if (sign && s != sign) return false;
    sign = s;
  }
  return true;
}

/// A convex polygon's triangles as a fan from vertex 0.
std::vector<int> fan(size_t n) {
  std::vector<int> t;
  for (size_t i = 1; i + 1 < n; ++i)
    t.insert(t.end(), {0, static_cast<int>(i), static_cast<int>(i + 1)});
  return t;
}

/// Ear clipping of a simple polygon into triangles (indices into `p`).
std::vector<int> triangulate(const std::vector<draw::Px>& p) {
  std::vector<int> idx(p.size()), tris;
  for (size_t i = 0; i < p.size(); ++i) idx[i] = static_cast<int>(i);
  const double orient = signed_area(p) >= 0 ? 1.0 : -1.0;
  auto cross = [&](int a, int b, int c) {
    return orient * ((p[b].x - p[a].x) * (p[c].y - p[a].y) - (p[b].y - p[a].y) * (p[c].x - p[a].x));
  };
  auto inside = [&](int a, int b, int c, int q) {
    return cross(a, b, q) >= 0 && cross(b, c, q) >= 0 && cross(c, a, q) >= 0;
  };
  int guard = 0;
  while (idx.size() > 3 && guard < 100000) {
    bool clipped = false;
    for (size_t i = 0; i < idx.size(); ++i) {
      const int a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i],
                c = idx[(i + 1) % idx.size()];
      if (cross(a, b, c) <= 0) continue;
      bool ear = true;
      for (int q : idx)
        if (q != a && q != b && q != c && inside(a, b, c, q)) {
          ear = false;
          break;
        }
      if (!ear) continue;
      tris.insert(tris.end(), {a, b, c});
      idx.erase(idx.begin() + static_cast<long>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // degenerate input: draw what was found
    ++guard;
  }
  if (idx.size() == 3) tris.insert(tris.end(), {idx[0], idx[1], idx[2]});
  return tris;
}

void add_stroke(ImDrawList* dl, const draw::Stroke& s) {
  std::vector<ImVec2> pts;
  for (draw::Px q : s.points) pts.push_back(v2(q));
  if (pts.size() >= 2)
    dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), col32(s.colour),
                    s.closed ? ImDrawFlags_Closed : 0, static_cast<float>(s.width));
}

/// Raw triangles of the polygon `p` in one colour (no anti-aliasing).
void add_triangles(ImDrawList* dl, const std::vector<draw::Px>& p, const std::vector<int>& tris,
                   draw::Rgba colour) {
  const ImVec2 uv = ImGui::GetFontTexUvWhitePixel();
  dl->PrimReserve(static_cast<int>(tris.size()), static_cast<int>(tris.size()));
  for (int i : tris) dl->PrimVtx(v2(p[i]), uv, col32(colour));
}

void add_fill(ImDrawList* dl, const draw::Fill& f) {
  if (f.points.size() < 3) return;
  const bool convex = is_convex(f.points);
  if (!f.antialias) {
    add_triangles(dl, f.points, convex ? fan(f.points.size()) : triangulate(f.points), f.colour);
    return;
  }
  // ImGui's anti-aliased fill wants clockwise points on screen (y down): negative area here.
  std::vector<ImVec2> pts;
  const bool ccw = signed_area(f.points) > 0;
  for (size_t i = 0; i < f.points.size(); ++i)
    pts.push_back(v2(f.points[ccw ? f.points.size() - 1 - i : i]));
  if (convex) {
    dl->AddConvexPolyFilled(pts.data(), static_cast<int>(pts.size()), col32(f.colour));
    return;
  }
  add_triangles(dl, f.points, triangulate(f.points), f.colour);
  // A hairline in the fill colour anti-aliases the edges the raw triangles leave hard.
  dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), col32(f.colour), ImDrawFlags_Closed,
                  1.0f);
}

void add_disc(ImDrawList* dl, const draw::Disc& d) {
  if (d.fill.a) dl->AddCircleFilled(v2(d.centre), static_cast<float>(d.radius), col32(d.fill));
  if (d.stroke.a)
    dl->AddCircle(v2(d.centre), static_cast<float>(d.radius), col32(d.stroke), 0,
                  static_cast<float>(d.width));
}

void add_text(ImDrawList* dl, ImFont* font, const draw::Text& t) {
  const float size = static_cast<float>(t.size);
  const ImVec2 extent = font->CalcTextSizeA(size, FLT_MAX, 0.0f, t.text.c_str());
  const float shift = t.anchor == draw::Anchor::kMiddle ? 0.5f * extent.x
                      : t.anchor == draw::Anchor::kEnd  ? extent.x
                                                        : 0.0f;
  // `at` is the baseline; ImGui places the top of the line box.
  const float ascent = font->Ascent * size / font->FontSize;
  const ImVec2 top(static_cast<float>(t.at.x) - shift, static_cast<float>(t.at.y) - ascent);
  const int v0 = dl->VtxBuffer.Size;
  if (!t.vertical) {
    dl->AddText(font, size, top, col32(t.colour), t.text.c_str());
    return;
  }
  // ImGui drops glyphs outside the clip rectangle on the CPU; rotated text may lie outside the
  // canvas before it is rotated, so it gets an unbounded one (the scissor is clamped).
  dl->PushClipRect(ImVec2(-1e5f, -1e5f), ImVec2(1e5f, 1e5f), false);
  dl->AddText(font, size, top, col32(t.colour), t.text.c_str());
  dl->PopClipRect();
  // Rotate what was just added by 90 degrees counter-clockwise about the anchor point.
  const float ax = static_cast<float>(t.at.x), ay = static_cast<float>(t.at.y);
  for (int i = v0; i < dl->VtxBuffer.Size; ++i) {
    ImVec2& q = dl->VtxBuffer[i].pos;
    const float dx = q.x - ax, dy = q.y - ay;
    q = ImVec2(ax + dy, ay - dx);
  }
}

/// What a frame's draw state needs: the font texture, blending.
struct DrawNeeds {
  bool textured = false, blended = false;
};

/// Hard-edged opaque fills (the camera's frames) need neither blending nor the font texture, and
/// the software rasterizer fills them several times faster without.
DrawNeeds needs(const draw::Canvas& c, bool widgets) {
  DrawNeeds n{widgets, widgets};
  for (const draw::Primitive& p : c.items) {
    if (std::holds_alternative<draw::Stroke>(p) || std::holds_alternative<draw::Text>(p))
      n.textured = n.blended = true;
    if (std::holds_alternative<draw::Disc>(p)) n.blended = true;
    if (const draw::Fill* f = std::get_if<draw::Fill>(&p))
      n.blended = n.blended || f->antialias || f->colour.a < 255;
  }
  return n;
}

/// Clears the target to the canvas's background and draws ImGui's lists with fixed-function GL.
void submit(const GlApi& gl, const ImDrawData& dd, const draw::Canvas& c, DrawNeeds n) {
  gl.ClearColor(c.background.r / 255.0f, c.background.g / 255.0f, c.background.b / 255.0f, 1.0f);
  gl.Enable(GL_SCISSOR_TEST);  // clear only the target, not all of a larger storage
  gl.Scissor(0, 0, c.width, c.height);
  gl.Clear(GL_COLOR_BUFFER_BIT);
  if (n.blended) {
    gl.Enable(GL_BLEND);
    gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  } else {
    gl.Disable(GL_BLEND);
  }
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_DEPTH_TEST);
  gl.Disable(GL_LIGHTING);
  gl.Enable(GL_SCISSOR_TEST);
  if (n.textured)
    gl.Enable(GL_TEXTURE_2D);
  else
    gl.Disable(GL_TEXTURE_2D);
  gl.ShadeModel(GL_SMOOTH);
  gl.TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
  gl.EnableClientState(GL_VERTEX_ARRAY);
  gl.EnableClientState(GL_TEXTURE_COORD_ARRAY);
  gl.EnableClientState(GL_COLOR_ARRAY);
  gl.MatrixMode(GL_PROJECTION);
  gl.LoadIdentity();
  gl.Ortho(0.0, c.width, c.height, 0.0, -1.0, 1.0);
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadIdentity();
  for (int n_list = 0; n_list < dd.CmdListsCount; ++n_list) {
    const ImDrawList* list = dd.CmdLists[n_list];
    const ImDrawVert* vtx = list->VtxBuffer.Data;
    const ImDrawIdx* idx = list->IdxBuffer.Data;
    for (const ImDrawCmd& cmd : list->CmdBuffer) {
      if (cmd.UserCallback) continue;
      const ImDrawVert* base = vtx + cmd.VtxOffset;
      gl.VertexPointer(2, GL_FLOAT, sizeof(ImDrawVert), &base->pos);
      gl.TexCoordPointer(2, GL_FLOAT, sizeof(ImDrawVert), &base->uv);
      gl.ColorPointer(4, GL_UNSIGNED_BYTE, sizeof(ImDrawVert), &base->col);
      const int x0 = std::clamp(static_cast<int>(cmd.ClipRect.x), 0, c.width);
      const int y0 = std::clamp(static_cast<int>(cmd.ClipRect.y), 0, c.height);
      const int x1 = std::clamp(static_cast<int>(cmd.ClipRect.z), 0, c.width);
      const int y1 = std::clamp(static_cast<int>(cmd.ClipRect.w), 0, c.height);
      if (x1 <= x0 || y1 <= y0) continue;
      gl.Scissor(x0, c.height - y1, x1 - x0, y1 - y0);
      gl.BindTexture(GL_TEXTURE_2D,
                     static_cast<GLuint>(reinterpret_cast<intptr_t>(cmd.GetTexID())));
      gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(cmd.ElemCount),
                      sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT,
                      idx + cmd.IdxOffset);
    }
  }
  gl.DisableClientState(GL_COLOR_ARRAY);
  gl.DisableClientState(GL_TEXTURE_COORD_ARRAY);
  gl.DisableClientState(GL_VERTEX_ARRAY);
  gl.Disable(GL_SCISSOR_TEST);
  gl.Finish();
}

}  // namespace

std::string font_path() {
  if (const char* env = std::getenv("PUSHBENCH_FONT"); env && *env) return env;
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

struct Rasterizer::Impl {
  ImGuiContext* ctx = nullptr;
  std::map<int, ImFont*> fonts;  // by size in half pixels
  bool atlas_dirty = true;
  GLuint texture = 0;
  std::string font_file;

  ImFont* font(double size) {
    const int key = std::max(2, static_cast<int>(std::lround(size * 2.0)));
    if (auto it = fonts.find(key); it != fonts.end()) return it->second;
    ImFontConfig cfg;
    cfg.OversampleH = 2;
    cfg.OversampleV = 2;
    ImFont* f = ImGui::GetIO().Fonts->AddFontFromFileTTF(
        font_file.c_str(), key * 0.5f, &cfg, ImGui::GetIO().Fonts->GetGlyphRangesDefault());
    if (!f) throw draw::RenderError(font_file + ": cannot load the TrueType font");
    fonts[key] = f;
    atlas_dirty = true;
    return f;
  }

  /// Builds the font atlas and uploads it as the texture ImGui's glyphs sample.
  void upload_atlas(const GlApi& gl) {
    ImGuiIO& io = ImGui::GetIO();
    io.Fonts->Build();
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    if (!texture) gl.GenTextures(1, &texture);
    gl.BindTexture(GL_TEXTURE_2D, texture);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
    io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(texture)));
    atlas_dirty = false;
  }
};

Rasterizer::Rasterizer(GlBackend backend)
    : gl_(GlContext::create(backend)), impl_(std::make_unique<Impl>()) {
  impl_->font_file = font_path();
  if (!std::filesystem::exists(impl_->font_file))
    throw draw::RenderError(impl_->font_file +
                            ": font not found (install fonts-dejavu-core or set PUSHBENCH_FONT)");
  std::lock_guard lock(imgui_mutex());
  impl_->ctx = ImGui::CreateContext();
  ImGui::SetCurrentContext(impl_->ctx);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
  ImGuiStyle& style = ImGui::GetStyle();
  style.AntiAliasedLines = true;
  style.AntiAliasedLinesUseTex = true;
  style.AntiAliasedFill = true;
  style.CircleTessellationMaxError = 0.2f;
  impl_->font(13.0);
}

Rasterizer::~Rasterizer() {
  std::lock_guard lock(imgui_mutex());
  if (impl_->texture) {
    gl_->make_current();
    gl_->gl().DeleteTextures(1, &impl_->texture);
  }
  ImGui::DestroyContext(impl_->ctx);
}

GlBackend Rasterizer::backend() const { return gl_->backend(); }
std::string Rasterizer::renderer() const { return gl_->renderer(); }

draw::Image Rasterizer::draw(const draw::Canvas& c) {
  draw::Image img;
  draw(c, img);
  return img;
}

void Rasterizer::draw(const draw::Canvas& c, draw::Image& out) { draw(c, out, UiInput{}, nullptr); }

void Rasterizer::draw(const draw::Canvas& c, draw::Image& out, const UiInput& input,
                      const std::function<void()>& widgets, double font_size) {
  std::lock_guard lock(imgui_mutex());
  ImGui::SetCurrentContext(impl_->ctx);
  gl_->bind_target(c.width, c.height);

  // Fonts first: the atlas cannot change inside a frame.
  for (const draw::Primitive& p : c.items)
    if (const draw::Text* t = std::get_if<draw::Text>(&p)) impl_->font(t->size);
  ImFont* widget_font = widgets ? impl_->font(font_size) : nullptr;
  if (impl_->atlas_dirty) impl_->upload_atlas(gl_->gl());

  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(c.width), static_cast<float>(c.height));
  io.DeltaTime = 1.0f / 30.0f;
  io.MousePos = input.x < 0 || input.y < 0 ? ImVec2(-FLT_MAX, -FLT_MAX) : ImVec2(input.x, input.y);
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = input.down[b];
  io.MouseWheel = input.wheel;
  if (widget_font) io.FontDefault = widget_font;
  ImGui::NewFrame();
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  for (const draw::Primitive& prim : c.items) {
    if (const draw::Stroke* s = std::get_if<draw::Stroke>(&prim))
      add_stroke(dl, *s);
    else if (const draw::Fill* f = std::get_if<draw::Fill>(&prim))
      add_fill(dl, *f);
    else if (const draw::Disc* d = std::get_if<draw::Disc>(&prim))
      add_disc(dl, *d);
    else if (const draw::Text* t = std::get_if<draw::Text>(&prim))
      add_text(dl, impl_->font(t->size), *t);
  }
  if (widgets) widgets();
  ImGui::Render();
  submit(gl_->gl(), *ImGui::GetDrawData(), c, needs(c, static_cast<bool>(widgets)));
  if (const GLenum e = gl_->gl().GetError(); e != GL_NO_ERROR)
    throw draw::RenderError(std::string(backend_name(gl_->backend())) + ": GL error " +
                            std::to_string(e) + " while drawing");
  gl_->read_pixels(out);
}

double text_width(const std::string& text, double size) {
  // Metrics of the real font at a reference size (CPU only, no GL); advances scale linearly.
  static const std::unique_ptr<ImFontAtlas> atlas = [] {
    auto a = std::make_unique<ImFontAtlas>();
    const std::string path = font_path();
    if (!std::filesystem::exists(path) || !a->AddFontFromFileTTF(path.c_str(), 64.0f))
      return std::unique_ptr<ImFontAtlas>();
    a->Build();
    return a;
  }();
  if (!atlas) return 0.55 * size * static_cast<double>(text.size());
  return atlas->Fonts[0]->CalcTextSizeA(static_cast<float>(size), FLT_MAX, 0.0f, text.c_str()).x;
}

}  // namespace pushbench::render
