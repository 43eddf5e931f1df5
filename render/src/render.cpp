#include "lineloc/render/render.h"

namespace lineloc::render {

std::vector<std::string> AvailableContextBackends() { return {"null"}; }

}  // namespace lineloc::render
