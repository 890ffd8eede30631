#include "calibration_window.hpp"

#include "apscr/link/station_link.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPainter>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>

#include <algorithm>
#include <chrono>

namespace apscr::app {
namespace {

constexpr int kCellsX = 8;
constexpr int kCellsY = 6;

localization::GrayImageView viewOf(const QImage& image) {
  return {image.constBits(), image.width(), image.height(),
          static_cast<std::ptrdiff_t>(image.bytesPerLine())};
}

}  // namespace

// --- Plots
// ----------------------------------------------------------------------------------------

CalibrationPlots::CalibrationPlots(QWidget* parent) : QWidget(parent) { setMinimumHeight(140); }

void CalibrationPlots::setResult(const std::optional<localization::CalibrationResult>& result,
                                 std::vector<std::array<int, 48>> per_view_cells) {
  result_ = result;
  cells_ = {};
  for (const auto& v : per_view_cells) {
    for (std::size_t i = 0; i < cells_.size(); ++i) cells_[i] += v[i];
  }
  update();
}

void CalibrationPlots::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(30, 32, 36));
  p.setPen(Qt::white);
  const int half = width() / 2;
  // Per-view error bars, with the line above which a view is dropped.
  p.drawText(6, 14, QCoreApplication::translate("Calibration", "per-view reprojection error (px)"));
  if (result_ && !result_->per_view_rms_px.empty()) {
    const auto& e = result_->per_view_rms_px;
    std::vector<double> sorted = e;
    std::sort(sorted.begin(), sorted.end());
    const double limit = std::max(3.0 * sorted[sorted.size() / 2], 0.5);
    const double top = std::max(limit, *std::max_element(e.begin(), e.end())) * 1.1;
    const int h = height() - 30;
    const double bar_w = static_cast<double>(half - 12) / static_cast<double>(e.size());
    for (std::size_t i = 0; i < e.size(); ++i) {
      const int bh = static_cast<int>(h * e[i] / top);
      p.fillRect(QRectF(6 + i * bar_w, height() - 6 - bh, std::max(1.0, bar_w - 2), bh),
                 QColor(80, 170, 255));
    }
    const int ly = height() - 6 - static_cast<int>(h * limit / top);
    p.setPen(QPen(QColor(230, 80, 80), 1, Qt::DashLine));
    p.drawLine(6, ly, half - 6, ly);
  }
  // Coverage: target points seen in each of the image's 8 x 6 cells.
  p.setPen(Qt::white);
  p.drawText(half + 6, 14, QCoreApplication::translate("Calibration", "coverage of the image"));
  const int max_count = std::max(1, *std::max_element(cells_.begin(), cells_.end()));
  const double cw = static_cast<double>(half - 12) / kCellsX;
  const double ch = static_cast<double>(height() - 26) / kCellsY;
  for (int y = 0; y < kCellsY; ++y) {
    for (int x = 0; x < kCellsX; ++x) {
      const int n = cells_[static_cast<std::size_t>(y * kCellsX + x)];
      const QColor c = n == 0 ? QColor(110, 30, 30) : QColor(30, 60 + 190 * n / max_count, 60);
      p.fillRect(QRectF(half + 6 + x * cw, 20 + y * ch, cw - 2, ch - 2), c);
    }
  }
}

// --- Window
// ----------------------------------------------------------------------------------------

CalibrationWindow::CalibrationWindow(link::StationLink* link, QWidget* parent)
    : QWidget(parent), link_(link) {
  setWindowTitle(QCoreApplication::translate("Calibration", "APSCR station: camera calibration"));
  auto* root = new QVBoxLayout(this);
  auto* top = new QHBoxLayout();
  top->addWidget(new QLabel(QCoreApplication::translate("Calibration", "Target"), this));
  target_edit_ = new QLineEdit("chessboard:9x6:0.025", this);
  target_edit_->setToolTip(QCoreApplication::translate(
      "Calibration",
      "KIND:COLSxROWS:SPACING_M, e.g. chessboard:9x6:0.025, acircles:4x11:0.02, irdots:7x5:0.04"));
  top->addWidget(target_edit_, 1);
  auto* load = new QPushButton(QCoreApplication::translate("Calibration", "Load folder..."), this);
  auto* grab = new QPushButton(QCoreApplication::translate("Calibration", "Grab live frame"), this);
  grab->setEnabled(link_ != nullptr);
  calibrate_ = new QPushButton(QCoreApplication::translate("Calibration", "Calibrate"), this);
  save_ = new QPushButton(QCoreApplication::translate("Calibration", "Save camera file..."), this);
  save_->setObjectName("calibration_save");
  save_->setEnabled(false);
  for (QPushButton* b : {load, grab, calibrate_, save_}) top->addWidget(b);
  root->addLayout(top);
  auto* middle = new QHBoxLayout();
  list_ = new QListWidget(this);
  list_->setObjectName("calibration_views");
  list_->setMinimumWidth(320);
  middle->addWidget(list_);
  image_ = new QLabel(
      QCoreApplication::translate("Calibration",
                                  "Load a folder of images or grab frames from the robot's camera"),
      this);
  image_->setMinimumSize(480, 360);
  image_->setAlignment(Qt::AlignCenter);
  middle->addWidget(image_, 1);
  root->addLayout(middle, 1);
  plots_ = new CalibrationPlots(this);
  root->addWidget(plots_);
  status_ = new QLabel(QCoreApplication::translate("Calibration", "No views yet"), this);
  status_->setObjectName("calibration_status");
  status_->setWordWrap(true);
  root->addWidget(status_);

  connect(load, &QPushButton::clicked, this, [this] {
    const QString folder = QFileDialog::getExistingDirectory(
        this, QCoreApplication::translate("Calibration", "Folder of calibration images"));
    if (!folder.isEmpty()) loadFolder(folder);
  });
  connect(grab, &QPushButton::clicked, this, &CalibrationWindow::grabLiveFrame);
  connect(calibrate_, &QPushButton::clicked, this, &CalibrationWindow::startCalibration);
  connect(save_, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(
        this, QCoreApplication::translate("Calibration", "Camera file"), "camera.yml",
        QCoreApplication::translate("Calibration", "OpenCV YAML (*.yml *.yaml)"));
    if (!path.isEmpty()) (void)saveTo(path);
  });
  connect(list_, &QListWidget::currentRowChanged, this, &CalibrationWindow::onSelect);
  timer_ = new QTimer(this);
  connect(timer_, &QTimer::timeout, this, &CalibrationWindow::onTick);
  timer_->start(33);
}

CalibrationWindow::~CalibrationWindow() {
  if (job_.valid()) job_.wait();  // the worker only touches its own copies
}

std::optional<localization::TargetSpec> CalibrationWindow::target() {
  const auto spec = localization::parseTargetSpec(target_edit_->text().toStdString());
  if (!spec) {
    status_->setText(QString::fromStdString(spec.status().message()));
    return std::nullopt;
  }
  return *spec;
}

void CalibrationWindow::runJob(std::function<JobResult(std::atomic<int>&)> job, QString what) {
  if (job_.valid()) {
    status_->setText(QCoreApplication::translate("Calibration", "Busy: %1").arg(job_what_));
    return;
  }
  progress_ = 0;
  job_what_ = what;
  job_ = std::async(std::launch::async, [this, job = std::move(job)] { return job(progress_); });
  calibrate_->setEnabled(false);
}

void CalibrationWindow::loadFolder(const QString& folder) {
  const auto spec = target();
  if (!spec) return;
  const QStringList names = QDir(folder).entryList(
      {"*.png", "*.jpg", "*.jpeg", "*.bmp", "*.tif", "*.tiff", "*.pgm"}, QDir::Files, QDir::Name);
  if (names.isEmpty()) {
    status_->setText(
        QCoreApplication::translate("Calibration", "No image files in %1").arg(folder));
    return;
  }
  progress_total_ = static_cast<int>(names.size());
  runJob(
      [folder, names, spec = *spec](std::atomic<int>& progress) {
        JobResult out;
        for (const QString& name : names) {
          QImage image(QDir(folder).filePath(name));
          ++progress;
          if (image.isNull()) {
            out.error +=
                QCoreApplication::translate("Calibration", "%1 cannot be read as an image; ")
                    .arg(name)
                    .toStdString();
            continue;
          }
          image = image.convertToFormat(QImage::Format_Grayscale8);
          out.views.push_back(
              {name.toStdString(), image, localization::detectTarget(viewOf(image), spec), 1});
        }
        return out;
      },
      QCoreApplication::translate("Calibration", "detecting the target in %1 images")
          .arg(names.size()));
}

void CalibrationWindow::grabLiveFrame() {
  if (link_ == nullptr) return;
  const auto spec = target();
  if (!spec) return;
  const auto frame = link_->latestFrame();
  if (!frame) {
    status_->setText(QCoreApplication::translate(
        "Calibration", "No camera frame from the robot yet (waiting for apscr_camera_frame)"));
    return;
  }
  QImage image(frame->width, frame->height, QImage::Format_Grayscale8);
  for (int y = 0; y < frame->height; ++y) {
    std::copy_n(frame->pixels.data() + static_cast<std::size_t>(y) * frame->width, frame->width,
                image.scanLine(y));
  }
  const std::string name = "live frame " + std::to_string(views_.size() + 1) + " (1/" +
                           std::to_string(frame->downscale) + " scale)";
  progress_total_ = 1;
  runJob(
      [image, name, spec = *spec, down = frame->downscale](std::atomic<int>& progress) {
        JobResult out;
        out.views.push_back({name, image, localization::detectTarget(viewOf(image), spec), down});
        ++progress;
        return out;
      },
      QCoreApplication::translate("Calibration", "detecting the target in the live frame"));
}

void CalibrationWindow::startCalibration() {
  const auto spec = target();
  if (!spec) return;
  if (views_.empty()) {
    status_->setText(QCoreApplication::translate("Calibration", "No views to calibrate from"));
    return;
  }
  std::vector<localization::CalibrationView> input;
  for (const View& v : views_) input.push_back({v.name, v.detection});
  const int w = views_.front().image.width();
  const int h = views_.front().image.height();
  for (const View& v : views_) {
    if (v.image.width() != w || v.image.height() != h) {
      status_->setText(
          QCoreApplication::translate("Calibration", "%1 has another size than the first view")
              .arg(QString::fromStdString(v.name)));
      return;
    }
  }
  // Live frames come downscaled: the camera file is for the camera's own pixels.
  const int down = views_.front().downscale;
  for (const View& v : views_) {
    if (v.downscale != down) {
      status_->setText(QCoreApplication::translate(
          "Calibration",
          "The views mix scales (folder images and live frames): calibrate one kind"));
      return;
    }
  }
  progress_total_ = 1;
  runJob(
      [input, spec = *spec, w, h, down](std::atomic<int>& progress) {
        JobResult out;
        auto r = localization::calibrate(input, spec, w, h);
        if (r) {
          out.result = std::move(r.value());
          localization::CameraModel& c = out.result->camera;
          c.fx *= down;
          c.fy *= down;
          c.cx = (c.cx + 0.5) * down - 0.5;
          c.cy = (c.cy + 0.5) * down - 0.5;
          c.width_px *= down;
          c.height_px *= down;
        } else {
          out.error = r.status().message();
        }
        ++progress;
        return out;
      },
      QCoreApplication::translate("Calibration", "calibrating"));
}

void CalibrationWindow::onTick() {
  ++ticks_;
  if (!job_.valid()) return;
  if (job_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
    status_->setText(QCoreApplication::translate("Calibration", "Working: %1 (%2 of %3)")
                         .arg(job_what_)
                         .arg(progress_.load())
                         .arg(progress_total_));
    return;
  }
  JobResult done = job_.get();
  calibrate_->setEnabled(true);
  for (View& v : done.views) views_.push_back(std::move(v));
  if (!done.views.empty() || !done.error.empty()) result_.reset();
  if (done.result) result_ = std::move(done.result);
  refreshList();
  QString text;
  if (result_) {
    text = QCoreApplication::translate("Calibration",
                                       "RMS reprojection error %1 px: %2 views used, %3 "
                                       "rejected; fx %4 fy %5 cx %6 cy %7; coverage %8 %")
               .arg(result_->rms_px, 0, 'f', 3)
               .arg(result_->used.size())
               .arg(result_->rejected.size())
               .arg(result_->camera.fx, 0, 'f', 1)
               .arg(result_->camera.fy, 0, 'f', 1)
               .arg(result_->camera.cx, 0, 'f', 1)
               .arg(result_->camera.cy, 0, 'f', 1)
               .arg(result_->coverage * 100.0, 0, 'f', 0);
    for (const auto& w : result_->warnings) {
      text +=
          "\n" +
          QCoreApplication::translate("Calibration", "WARNING: %1").arg(QString::fromStdString(w));
    }
  } else {
    const auto found = std::count_if(views_.begin(), views_.end(),
                                     [](const View& v) { return v.detection.found; });
    text = QCoreApplication::translate("Calibration",
                                       "%1 views, the target found in %2; press Calibrate")
               .arg(views_.size())
               .arg(found);
  }
  if (!done.error.empty()) text += "\n" + QString::fromStdString(done.error);
  status_->setText(text);
  save_->setEnabled(result_.has_value());
  // Coverage cells per view, for the plot.
  std::vector<std::array<int, 48>> cells;
  for (const View& v : views_) {
    std::array<int, 48> c{};
    if (v.detection.found) {
      for (const auto& p : v.detection.points_px) {
        const int x =
            std::clamp(static_cast<int>(p.x() * kCellsX / v.image.width()), 0, kCellsX - 1);
        const int y =
            std::clamp(static_cast<int>(p.y() * kCellsY / v.image.height()), 0, kCellsY - 1);
        ++c[static_cast<std::size_t>(y * kCellsX + x)];
      }
    }
    cells.push_back(c);
  }
  plots_->setResult(result_, std::move(cells));
  if (list_->currentRow() < 0 && list_->count() > 0) list_->setCurrentRow(0);
}

void CalibrationWindow::refreshList() {
  const int row = list_->currentRow();
  list_->clear();
  for (const View& v : views_) {
    QString line = QString::fromStdString(v.name);
    if (!v.detection.found) {
      line = QCoreApplication::translate("Calibration", "%1  -  no target: %2")
                 .arg(line, QString::fromStdString(v.detection.why_not));
    } else if (result_) {
      const auto used = std::find(result_->used.begin(), result_->used.end(), v.name);
      if (used != result_->used.end()) {
        line = QCoreApplication::translate("Calibration", "%1  -  %2 px")
                   .arg(line, QString::number(result_->per_view_rms_px[static_cast<std::size_t>(
                                                  used - result_->used.begin())],
                                              'f', 3));
      } else {
        for (const auto& r : result_->rejected) {
          if (r.name == v.name) {
            line = QCoreApplication::translate("Calibration", "%1  -  dropped: %2")
                       .arg(line, QString::fromStdString(r.reason));
          }
        }
      }
    } else {
      line = QCoreApplication::translate("Calibration", "%1  -  %2 points")
                 .arg(line, QString::number(v.detection.points_px.size()));
    }
    list_->addItem(line);
  }
  if (row >= 0 && row < list_->count()) list_->setCurrentRow(row);
}

void CalibrationWindow::onSelect() {
  const int row = list_->currentRow();
  if (row < 0 || row >= static_cast<int>(views_.size())) return;
  const View& v = views_[static_cast<std::size_t>(row)];
  QImage shown = v.image.convertToFormat(QImage::Format_RGB32);
  QPainter p(&shown);
  p.setRenderHint(QPainter::Antialiasing);
  const auto& pts = v.detection.points_px;
  if (v.detection.found && !pts.empty()) {
    // The grid order as a polyline, the first point red: a wrong order shows at a glance.
    p.setPen(QPen(QColor(255, 200, 0), 1));
    for (std::size_t i = 1; i < pts.size(); ++i) {
      p.drawLine(QPointF(pts[i - 1].x(), pts[i - 1].y()), QPointF(pts[i].x(), pts[i].y()));
    }
    for (std::size_t i = 0; i < pts.size(); ++i) {
      p.setPen(QPen(i == 0 ? QColor(255, 40, 40) : QColor(40, 255, 80), 2));
      p.drawEllipse(QPointF(pts[i].x(), pts[i].y()), 4, 4);
    }
  }
  p.end();
  image_->setPixmap(QPixmap::fromImage(shown).scaled(image_->size(), Qt::KeepAspectRatio,
                                                     Qt::SmoothTransformation));
}

bool CalibrationWindow::saveTo(const QString& path) {
  if (!result_) {
    status_->setText(
        QCoreApplication::translate("Calibration", "Nothing to save: calibrate first"));
    return false;
  }
  try {
    localization::writeCalibrationFile(path.toStdString(), *result_);
  } catch (const std::exception& e) {
    status_->setText(QCoreApplication::translate("Calibration", "Not saved: %1").arg(e.what()));
    return false;
  }
  status_->setText(
      status_->text() + "\n" +
      QCoreApplication::translate(
          "Calibration", "Saved %1 (an apscr-onboard using this file takes it within a second)")
          .arg(path));
  return true;
}

}  // namespace apscr::app
