// `visbuf view`: the interactive viewer (src/view/).
#include "app/commands.h"
#include "view/viewer.h"

namespace vb::app {

int runView(const CommonOptions& common, const view::ViewerOptions& options) {
    view::ViewerOptions o = options;
    o.time = common.time;
    o.meshProcessing = common.meshProcessing;
    return view::runViewer(contextOptions(common, {o.scene}), o);
}

}  // namespace vb::app
