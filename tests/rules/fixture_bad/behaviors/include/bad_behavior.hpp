#pragma once
// A deliberately broken file: the dependency-rules test must reject this tree.
#include <QWidget>
