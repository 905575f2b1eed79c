#pragma once

namespace viewseq::widgets {

// Registers the widgets library's Qt resources (icons, default settings). The library is
// static, so the linker drops its resource object unless something refers to it: every
// widget that shows an icon calls this first. Safe to call many times.
void EnsureWidgetResources();

}  // namespace viewseq::widgets
