#pragma once

#include <QObject>
#include <QString>
#include <QUndoStack>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/route/route_files.h"
#include "widgets/map_scene.h"

namespace viewseq::widgets {

// A route as the studio edits it: a polyline on the ground and the spacing of its
// viewpoints. Locations are derived (PlaceRouteLocations), never stored as edits.
struct StudioRoute {
  int id = 0;
  QString name;
  std::vector<Eigen::Vector2d> vertices;
  double spacing_m = 10.0;
  bool visible = true;
  bool editable = true;  // false for the world's built-in routes shown for reference

  bool operator==(const StudioRoute& other) const = default;
  double LengthM() const;
};

// Viewpoints of a route, placed by the engine (engine/route PlaceLocations): one every
// `spacing_m` along each segment, facing along it; at each turn two locations at the vertex,
// one per direction of the two segments that meet there. Empty while the route has fewer than
// two distinct vertices.
std::vector<SceneLocation> PlaceRouteLocations(const std::vector<Eigen::Vector2d>& vertices,
                                               double spacing_m, double height_m = 1.2);

// The spacing with which PlaceRouteLocations puts locations at `positions` (ground-plane
// positions of a route's locations in order, e.g. a route package's): `recorded` first (a
// package's manifest records its spacing from format 1.2), then the gaps between consecutive
// positions along the route; nullopt when no spacing reproduces them within 1 cm.
std::optional<double> SpacingThatPlaces(const std::vector<Eigen::Vector2d>& vertices,
                                        const std::vector<Eigen::Vector2d>& positions,
                                        std::optional<double> recorded = std::nullopt);

// The colour a route is drawn in (one of a few distinct hues, by id).
Rgb RouteColor(int route_id);

// The routes of a project, edited only through the undo stack (every mutating method below
// pushes a command). Routes that are not editable are only shown or hidden: the other edits
// leave them as they are. Signals RoutesChanged after each change, including undo and redo.
// GUI thread only.
class RouteDocument : public QObject {
  Q_OBJECT

 public:
  explicit RouteDocument(QObject* parent = nullptr);

  QUndoStack* undo_stack() { return &undo_stack_; }
  const std::vector<StudioRoute>& routes() const { return routes_; }
  const StudioRoute* Find(int id) const;
  int IndexOf(int id) const;

  // Edits (undoable). Return the id of a created route.
  int AddRoute(const QString& name, const std::vector<Eigen::Vector2d>& vertices = {},
               double spacing_m = 10.0);
  int DuplicateRoute(int id);
  void RemoveRoute(int id);
  void RenameRoute(int id, const QString& name);
  void SetRouteVisible(int id, bool visible);
  void SetSpacing(int id, double spacing_m);
  void AddVertex(int id, const Eigen::Vector2d& point);
  void InsertVertex(int id, int index, const Eigen::Vector2d& point);
  void RemoveVertex(int id, int index);
  // Consecutive moves of the same vertex merge into one undo step until EndVertexMove.
  void MoveVertex(int id, int index, const Eigen::Vector2d& point);
  void EndVertexMove();
  void SetVertices(int id, const std::vector<Eigen::Vector2d>& vertices, const QString& text);

  // Replaces all routes without an undo step (project load); clears the undo stack.
  void Reset(const std::vector<StudioRoute>& routes);

  // Routes as the map view draws them (visible ones, with their locations).
  std::vector<SceneRoute> SceneRoutes() const;

  // Direct state change used by the undo commands; not for callers.
  void ApplyState(const std::vector<StudioRoute>& routes);
  int NextId() { return next_id_++; }

 signals:
  void RoutesChanged();

 private:
  void PushState(const std::vector<StudioRoute>& after, const QString& text, int merge_id = -1);

  std::vector<StudioRoute> routes_;
  QUndoStack undo_stack_;
  int next_id_ = 1;
  bool move_open_ = false;
};

// The engine's form of a route (engine/route/route_files.h) and back; the studio keeps no
// camera height (the engine's default is written, a stored one is not kept).
StoredRoute ToStoredRoute(const StudioRoute& route);
StudioRoute FromStoredRoute(const StoredRoute& route);

// Routes files, read and written by the engine (engine/route/route_files.h): its JSON route
// format and a CSV of vertices (`route,x,y` with a header). Readers throw InputError naming
// file, line and field; writers are atomic.
std::vector<StudioRoute> ReadRoutesJson(const std::string& path);
void WriteRoutesJson(const std::string& path, const std::vector<StudioRoute>& routes);
std::vector<StudioRoute> ReadRoutesCsv(const std::string& path);
void WriteRoutesCsv(const std::string& path, const std::vector<StudioRoute>& routes);

}  // namespace viewseq::widgets
