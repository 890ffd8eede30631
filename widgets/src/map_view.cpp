#include "apscr/widgets/map_view.hpp"

#include "apscr/widgets/model/plant_scene.hpp"

#include <QVTKOpenGLStereoWidget.h>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace apscr::widgets {
namespace {

// A filled (polygon) or open (line) outline at height z, world metres.
vtkSmartPointer<vtkActor> outlineActor(const std::vector<Eigen::Vector2d>& outline, double z,
                                       bool filled, const double rgb[3]) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> cells;
  cells->InsertNextCell(static_cast<vtkIdType>(outline.size() + (filled ? 0 : 0)));
  for (const auto& p : outline) {
    cells->InsertCellPoint(points->InsertNextPoint(p.x(), p.y(), z));
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  if (filled) {
    poly->SetPolys(cells);
  } else {
    poly->SetLines(cells);
  }
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
  actor->GetProperty()->SetLineWidth(3.0f);
  return actor;
}

}  // namespace

struct MapView::Impl {
  core::PlantLayout layout;
  QVTKOpenGLStereoWidget* vtk_widget = nullptr;  ///< a native child window: the rest of the
                                                 ///< station stays off OpenGL compositing
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkSmartPointer<vtkActor> robot;
  vtkSmartPointer<vtkActor> heading;
  vtkSmartPointer<vtkActor> landmarks;
  vtkSmartPointer<vtkActor> path;
  std::size_t path_points = 0;
  core::Pose2 drawn_pose;
  bool dirty = true;
  bool live = false;
  int renders = 0;
};

MapView::MapView(const core::PlantLayout& layout, QWidget* parent)
    : QWidget(parent), impl_(std::make_unique<Impl>()) {
  impl_->layout = layout;
  auto* box = new QVBoxLayout(this);
  box->setContentsMargins(0, 0, 0, 0);
  impl_->vtk_widget = new QVTKOpenGLStereoWidget(this);
  impl_->vtk_widget->setRenderWindow(impl_->window);
  box->addWidget(impl_->vtk_widget);
  impl_->window->AddRenderer(impl_->renderer);
  impl_->renderer->SetBackground(0.12, 0.13, 0.15);

  const model::PlantScene scene = model::buildPlantScene(layout);
  const double conveyor_rgb[3] = {0.35, 0.36, 0.38};
  const double strip_rgb[3] = {0.85, 0.35, 0.10};
  const double fence_rgb[3] = {0.95, 0.85, 0.10};
  impl_->renderer->AddActor(outlineActor(scene.conveyor, 0.0, true, conveyor_rgb));
  impl_->renderer->AddActor(outlineActor(scene.strip, 0.01, true, strip_rgb));
  impl_->renderer->AddActor(outlineActor({scene.fence[0], scene.fence[1]}, 0.02, false, fence_rgb));

  // The robot is drawn in its own frame and placed by the actor's pose: moving it touches
  // no geometry.
  const core::Pose2 origin{};
  const model::RobotShape shape = model::robotShape(layout, origin);
  const double robot_rgb[3] = {0.20, 0.55, 0.95};
  impl_->robot =
      outlineActor({shape.footprint.begin(), shape.footprint.end()}, 0.05, true, robot_rgb);
  const double heading_rgb[3] = {1.0, 1.0, 1.0};
  impl_->heading =
      outlineActor({Eigen::Vector2d{0.0, 0.0}, shape.heading_tip}, 0.06, false, heading_rgb);
  impl_->renderer->AddActor(impl_->robot);
  impl_->renderer->AddActor(impl_->heading);

  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  const double cx = 0.5 * (layout.conveyor.min_x_m + layout.conveyor.max_x_m);
  const double cy = 0.5 * (layout.conveyor.min_y_m + layout.conveyor.max_y_m) - 0.5;
  camera->SetFocalPoint(cx, cy, 0.0);
  camera->SetPosition(cx, cy, 100.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  setRobotPose(origin, false);
}

MapView::~MapView() = default;

void MapView::setLandmarks(const std::vector<core::Pose2>& centres, double side_m) {
  if (impl_->landmarks) impl_->renderer->RemoveActor(impl_->landmarks);
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> cells;
  const double h = 0.5 * side_m;
  for (const auto& c : centres) {
    cells->InsertNextCell(4);
    for (const Eigen::Vector2d& corner : {Eigen::Vector2d(-h, -h), Eigen::Vector2d(h, -h),
                                          Eigen::Vector2d(h, h), Eigen::Vector2d(-h, h)}) {
      const Eigen::Vector2d p = c.transformPoint(corner);
      cells->InsertCellPoint(points->InsertNextPoint(p.x(), p.y(), 0.08));
    }
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetPolys(cells);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  impl_->landmarks = vtkSmartPointer<vtkActor>::New();
  impl_->landmarks->SetMapper(mapper);
  impl_->landmarks->GetProperty()->SetColor(0.55, 0.85, 1.0);
  impl_->landmarks->GetProperty()->SetOpacity(0.8);
  impl_->renderer->AddActor(impl_->landmarks);
  impl_->dirty = true;
}

void MapView::setPath(const std::vector<Eigen::Vector2d>& points) {
  if (impl_->path) impl_->renderer->RemoveActor(impl_->path);
  impl_->path = nullptr;
  impl_->path_points = points.size();
  if (points.size() >= 2) {
    const double path_rgb[3] = {0.40, 0.95, 0.55};
    impl_->path = outlineActor(points, 0.04, false, path_rgb);
    impl_->path->GetProperty()->SetLineWidth(2.0f);
    impl_->renderer->AddActor(impl_->path);
  }
  impl_->dirty = true;
}

std::size_t MapView::pathPointCount() const { return impl_->path_points; }

void MapView::setRobotPose(const core::Pose2& pose, bool live) {
  // Drawn again only when the change shows: half a pixel, half a degree, or live / stale. A
  // robot standing still (its fused pose jitters by micrometres) costs no render at all; on
  // software OpenGL a render of the map is most of the station's work.
  const double metres_per_pixel =
      2.0 * impl_->renderer->GetActiveCamera()->GetParallelScale() / std::max(1, height());
  const core::Pose2& was = impl_->drawn_pose;
  const bool shows =
      live != impl_->live ||
      std::hypot(pose.x_m - was.x_m, pose.y_m - was.y_m) >= 0.5 * metres_per_pixel ||
      std::abs(core::radToDeg(core::wrapAngleRad(pose.yaw_rad - was.yaw_rad))) >= 0.5;
  if (!shows && impl_->renders > 0) return;
  impl_->drawn_pose = pose;
  impl_->live = live;
  const double yaw_deg = core::radToDeg(pose.yaw_rad);
  for (vtkActor* actor : {impl_->robot.Get(), impl_->heading.Get()}) {
    actor->SetPosition(pose.x_m, pose.y_m, 0.0);
    actor->SetOrientation(0.0, 0.0, yaw_deg);
  }
  impl_->robot->GetProperty()->SetOpacity(live ? 1.0 : 0.35);
  impl_->dirty = true;
}

void MapView::render() {
  if (!impl_->dirty || !isVisible()) return;
  impl_->dirty = false;
  // Fit the whole conveyor (with a margin) whatever the widget's shape.
  const double aspect = std::max(1.0, static_cast<double>(width())) / std::max(1, height());
  const double half_w = 0.5 * impl_->layout.conveyor.width_m() + 2.0;
  const double half_h = 0.5 * impl_->layout.conveyor.depth_m() + 2.5;
  impl_->renderer->GetActiveCamera()->SetParallelScale(std::max(half_h, half_w / aspect));
  impl_->window->Render();
  ++impl_->renders;
}

core::Pose2 MapView::drawnRobotPose() const {
  const double* p = impl_->robot->GetPosition();
  const double* o = impl_->robot->GetOrientation();
  return {p[0], p[1], core::degToRad(o[2])};
}

void MapView::resizeEvent(QResizeEvent* event) {
  impl_->dirty = true;  // the camera's scale follows the widget's shape
  QWidget::resizeEvent(event);
}

int MapView::renderCount() const { return impl_->renders; }

}  // namespace apscr::widgets
