// The browser viewer's one page (HTML and script), served at "/".
#pragma once

#include <string_view>

namespace aura {

std::string_view ViewerPage();

}  // namespace aura
