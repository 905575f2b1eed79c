#include "widgets/route_document.h"

#include <QUndoCommand>
#include <cmath>
#include <set>

#include "engine/core/error.h"
#include "engine/route/placement.h"
#include "engine/route/route.h"

namespace viewseq::widgets {
namespace {

// One undoable change: the routes before and after. Route lists are small, so whole-state
// snapshots keep every command trivially correct (and drags merge by keeping the first
// "before").
class RouteStateCommand : public QUndoCommand {
 public:
  RouteStateCommand(RouteDocument* document, std::vector<StudioRoute> before,
                    std::vector<StudioRoute> after, const QString& text, int merge_id)
      : QUndoCommand(text),
        document_(document),
        before_(std::move(before)),
        after_(std::move(after)),
        merge_id_(merge_id) {}

  void undo() override { document_->ApplyState(before_); }
  void redo() override { document_->ApplyState(after_); }
  int id() const override { return merge_id_; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* next = dynamic_cast<const RouteStateCommand*>(other);
    if (next == nullptr || next->merge_id_ != merge_id_ || merge_id_ < 0 || closed_) return false;
    after_ = next->after_;
    return true;
  }
  void Close() { closed_ = true; }

 private:
  RouteDocument* document_;
  std::vector<StudioRoute> before_, after_;
  int merge_id_;
  bool closed_ = false;
};

constexpr int kMoveMergeId = 1000;

}  // namespace

double StudioRoute::LengthM() const {
  double length = 0;
  for (std::size_t i = 1; i < vertices.size(); ++i)
    length += (vertices[i] - vertices[i - 1]).norm();
  return length;
}

std::vector<SceneLocation> PlaceRouteLocations(const std::vector<Eigen::Vector2d>& vertices,
                                               double spacing_m, double height_m) {
  std::vector<SceneLocation> out;
  Route route;
  route.vertices = vertices;
  route.camera_height_m = height_m;
  if (!(spacing_m > 0) || WithoutZeroLengthSegments(route).vertices.size() < 2) return out;
  PlacementOptions options;
  options.spacing_m = spacing_m;
  for (const Location& location : PlaceLocations(route, options)) {
    SceneLocation s;
    s.id = static_cast<int>(out.size());
    s.name = location.id;
    s.position = Eigen::Vector3d(location.position.x(), location.position.y(), height_m);
    s.heading_rad = location.heading_rad;
    out.push_back(std::move(s));
  }
  return out;
}

std::optional<double> SpacingThatPlaces(const std::vector<Eigen::Vector2d>& vertices,
                                        const std::vector<Eigen::Vector2d>& positions,
                                        std::optional<double> recorded) {
  auto places = [&](double spacing) {
    const std::vector<SceneLocation> placed = PlaceRouteLocations(vertices, spacing);
    if (placed.size() != positions.size()) return false;
    for (std::size_t k = 0; k < placed.size(); ++k) {
      if ((placed[k].position.head<2>() - positions[k]).norm() >= 0.01) return false;
    }
    return true;
  };
  if (recorded && *recorded > 0 && !positions.empty() && places(*recorded)) return recorded;
  if (positions.size() < 2) return std::nullopt;
  std::set<long> tried;  // gaps in millimetres
  for (std::size_t i = 1; i < positions.size(); ++i) {
    const double gap = (positions[i] - positions[i - 1]).norm();
    if (gap < 1e-3 || !tried.insert(std::lround(gap * 1000)).second) continue;
    if (places(gap)) return gap;
  }
  return std::nullopt;
}

RouteDocument::RouteDocument(QObject* parent) : QObject(parent) {}

const StudioRoute* RouteDocument::Find(int id) const {
  const int i = IndexOf(id);
  return i < 0 ? nullptr : &routes_[i];
}

int RouteDocument::IndexOf(int id) const {
  for (std::size_t i = 0; i < routes_.size(); ++i) {
    if (routes_[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

void RouteDocument::ApplyState(const std::vector<StudioRoute>& routes) {
  routes_ = routes;
  for (const StudioRoute& r : routes_) next_id_ = std::max(next_id_, r.id + 1);
  emit RoutesChanged();
}

void RouteDocument::PushState(const std::vector<StudioRoute>& after, const QString& text,
                              int merge_id) {
  if (after == routes_) return;
  undo_stack_.push(new RouteStateCommand(this, routes_, after, text, merge_id));
}

int RouteDocument::AddRoute(const QString& name, const std::vector<Eigen::Vector2d>& vertices,
                            double spacing_m) {
  std::vector<StudioRoute> after = routes_;
  StudioRoute r;
  r.id = NextId();
  r.name = name;
  r.vertices = vertices;
  r.spacing_m = spacing_m;
  after.push_back(r);
  PushState(after, tr("Add route %1").arg(name));
  return r.id;
}

int RouteDocument::DuplicateRoute(int id) {
  const StudioRoute* source = Find(id);
  if (source == nullptr) return -1;
  std::vector<StudioRoute> after = routes_;
  StudioRoute r = *source;
  r.id = NextId();
  r.name = tr("%1 copy").arg(source->name);
  r.editable = true;
  after.push_back(r);
  PushState(after, tr("Duplicate route %1").arg(source->name));
  return r.id;
}

void RouteDocument::RemoveRoute(int id) {
  const int i = IndexOf(id);
  if (i < 0 || !routes_[i].editable) return;
  std::vector<StudioRoute> after = routes_;
  const QString name = after[i].name;
  after.erase(after.begin() + i);
  PushState(after, tr("Delete route %1").arg(name));
}

void RouteDocument::RenameRoute(int id, const QString& name) {
  const int i = IndexOf(id);
  if (i < 0 || !routes_[i].editable) return;
  std::vector<StudioRoute> after = routes_;
  after[i].name = name;
  PushState(after, tr("Rename route to %1").arg(name));
}

void RouteDocument::SetRouteVisible(int id, bool visible) {
  const int i = IndexOf(id);
  if (i < 0) return;
  std::vector<StudioRoute> after = routes_;
  after[i].visible = visible;
  PushState(after, visible ? tr("Show route") : tr("Hide route"));
}

void RouteDocument::SetSpacing(int id, double spacing_m) {
  const int i = IndexOf(id);
  if (i < 0 || !routes_[i].editable || !(spacing_m > 0)) return;
  std::vector<StudioRoute> after = routes_;
  after[i].spacing_m = spacing_m;
  PushState(after, tr("Set spacing to %1 m").arg(spacing_m));
}

void RouteDocument::AddVertex(int id, const Eigen::Vector2d& point) {
  const int i = IndexOf(id);
  if (i < 0) return;
  InsertVertex(id, static_cast<int>(routes_[i].vertices.size()), point);
}

void RouteDocument::InsertVertex(int id, int index, const Eigen::Vector2d& point) {
  const int i = IndexOf(id);
  if (i < 0 || !routes_[i].editable || index < 0 ||
      index > static_cast<int>(routes_[i].vertices.size()))
    return;
  std::vector<StudioRoute> after = routes_;
  after[i].vertices.insert(after[i].vertices.begin() + index, point);
  PushState(after, tr("Add vertex"));
}

void RouteDocument::RemoveVertex(int id, int index) {
  const int i = IndexOf(id);
  if (i < 0 || !routes_[i].editable || index < 0 ||
      index >= static_cast<int>(routes_[i].vertices.size()))
    return;
  std::vector<StudioRoute> after = routes_;
  after[i].vertices.erase(after[i].vertices.begin() + index);
  PushState(after, tr("Delete vertex"));
}

void RouteDocument::MoveVertex(int id, int index, const Eigen::Vector2d& point) {
  const int i = IndexOf(id);
  if (i < 0 || !routes_[i].editable || index < 0 ||
      index >= static_cast<int>(routes_[i].vertices.size()))
    return;
  std::vector<StudioRoute> after = routes_;
  after[i].vertices[index] = point;
  if (!move_open_) {
    // A new drag: close the previous command so this one does not merge into it.
    if (undo_stack_.count() > 0 && undo_stack_.index() == undo_stack_.count()) {
      auto* last = const_cast<QUndoCommand*>(undo_stack_.command(undo_stack_.count() - 1));
      if (auto* cmd = dynamic_cast<RouteStateCommand*>(last)) cmd->Close();
    }
    move_open_ = true;
  }
  PushState(after, tr("Move vertex"), kMoveMergeId);
}

void RouteDocument::EndVertexMove() {
  move_open_ = false;
  if (undo_stack_.count() > 0 && undo_stack_.index() == undo_stack_.count()) {
    auto* last = const_cast<QUndoCommand*>(undo_stack_.command(undo_stack_.count() - 1));
    if (auto* cmd = dynamic_cast<RouteStateCommand*>(last)) cmd->Close();
  }
}

void RouteDocument::SetVertices(int id, const std::vector<Eigen::Vector2d>& vertices,
                                const QString& text) {
  const int i = IndexOf(id);
  if (i < 0 || !routes_[i].editable) return;
  std::vector<StudioRoute> after = routes_;
  after[i].vertices = vertices;
  PushState(after, text);
}

void RouteDocument::Reset(const std::vector<StudioRoute>& routes) {
  undo_stack_.clear();
  move_open_ = false;
  ApplyState(routes);
  undo_stack_.setClean();
}

Rgb RouteColor(int route_id) {
  // Distinct hues that read on the dark map background; the reference routes' violet is not
  // among them.
  static const Rgb kPalette[] = {{0.98, 0.55, 0.10}, {0.20, 0.80, 0.95}, {0.55, 0.90, 0.25},
                                 {0.98, 0.35, 0.55}, {0.98, 0.85, 0.20}, {0.35, 0.55, 1.00},
                                 {0.95, 0.60, 0.85}, {0.30, 0.90, 0.70}};
  constexpr int n = sizeof(kPalette) / sizeof(kPalette[0]);
  return kPalette[((route_id % n) + n) % n];
}

std::vector<SceneRoute> RouteDocument::SceneRoutes() const {
  std::vector<SceneRoute> out;
  int with_locations = 0;
  for (const StudioRoute& r : routes_) {
    if (!r.visible) continue;
    SceneRoute s;
    s.id = r.id;
    s.name = r.name.toStdString();
    s.vertices = r.vertices;
    s.locations = PlaceRouteLocations(r.vertices, r.spacing_m);
    s.editable = r.editable;
    s.color = r.editable ? RouteColor(r.id - 1) : Rgb{0.75, 0.45, 0.95};
    if (!s.locations.empty()) ++with_locations;
    out.push_back(std::move(s));
  }
  // Every route's locations are P00, P01, ...: with several routes on the map the labels say
  // which route they belong to.
  if (with_locations > 1) {
    for (SceneRoute& s : out) {
      for (SceneLocation& l : s.locations) l.name = s.name + ":" + l.name;
    }
  }
  return out;
}

StoredRoute ToStoredRoute(const StudioRoute& r) {
  StoredRoute s;
  s.id = r.id;
  s.route.name = r.name.toStdString();
  s.route.vertices = r.vertices;
  s.spacing_m = r.spacing_m;
  s.visible = r.visible;
  s.editable = r.editable;
  return s;
}

StudioRoute FromStoredRoute(const StoredRoute& s) {
  StudioRoute r;
  r.id = s.id;
  r.name = QString::fromStdString(s.route.name);
  r.vertices = s.route.vertices;
  r.spacing_m = s.spacing_m;
  r.visible = s.visible;
  r.editable = s.editable;
  return r;
}

namespace {

std::vector<StudioRoute> FromStored(const std::vector<StoredRoute>& stored) {
  std::vector<StudioRoute> routes;
  for (const StoredRoute& s : stored) routes.push_back(FromStoredRoute(s));
  return routes;
}

std::vector<StoredRoute> ToStored(const std::vector<StudioRoute>& routes) {
  std::vector<StoredRoute> stored;
  for (const StudioRoute& r : routes) stored.push_back(ToStoredRoute(r));
  return stored;
}

}  // namespace

std::vector<StudioRoute> ReadRoutesJson(const std::string& path) {
  return FromStored(ReadStoredRoutesJson(path));
}

void WriteRoutesJson(const std::string& path, const std::vector<StudioRoute>& routes) {
  WriteStoredRoutesJson(path, ToStored(routes));
}

std::vector<StudioRoute> ReadRoutesCsv(const std::string& path) {
  return FromStored(ReadStoredRoutesCsv(path));
}

void WriteRoutesCsv(const std::string& path, const std::vector<StudioRoute>& routes) {
  WriteStoredRoutesCsv(path, ToStored(routes));
}

}  // namespace viewseq::widgets
