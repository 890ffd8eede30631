// A deliberately broken file: the dependency-rules test must reject this tree.
#include <dds/dds.h>
#include <opencv2/core.hpp>
