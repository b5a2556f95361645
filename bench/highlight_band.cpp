// Measures the highlight band of renders of a cylinder (supplement Fig. 12; issue 21):
// for each image, the luminance profile across the middle rows, its band's full width
// at half maximum above the diffuse level and its edge (the 10-90 % rise of a flank as
// steep as the band's at half height; render/highlight_band.h), in pixels and in
// cylinder widths; a Markdown table on standard output (exit code 2 if an image has no
// band the measure can find).
//
//   build/bench/highlight_band [--rows F] [--captions] IMAGE...   (EXR, PFM or PNG)
//
// --rows: the fraction of the image's height around its middle that is averaged
// (default 0.2); --captions: one line per image instead of the table, the width and
// edge in cylinder widths (for scripts/plot/renders.py sheet --caption).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <loom/core/error.h>
#include <loom/io/formats/image_file.h>
#include <loom/render/highlight_band.h>

int main(int argc, char** argv) {
    using namespace loom;
    double rows = 0.2;
    bool captions = false;
    std::vector<std::string> images;
    const char* usage = "usage: highlight_band [--rows F] [--captions] IMAGE...\n";
    bool bad = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--help" || arg == "-h") {
            std::fputs(usage, stdout);
            return 0;
        }
        if (arg == "--captions")
            captions = true;
        else if (arg == "--rows" && i + 1 < argc)
            rows = std::atof(argv[++i]);
        else if (arg.rfind("--", 0) == 0)
            bad = true;
        else
            images.push_back(arg);
    }
    if (bad || images.empty() || !(rows > 0 && rows <= 1)) {
        std::fputs(usage, stderr);
        return 2;
    }
    if (!captions)
        std::printf(
            "| image | band width (px) | of the cylinder | edge (px) | of the cylinder | "
            "base | top |\n| --- | --- | --- | --- | --- | --- | --- |\n");
    int failed = 0;
    for (const std::string& path : images) {
        try {
            const render::Image img = io::read_image(path);
            const int half = std::max(1, int(0.5 * rows * img.height));
            const render::HighlightBand b = render::measure_band(render::column_profile(
                img, img.height / 2 - half, img.height / 2 + half));
            if (captions)
                std::printf("band %.3f, edge %.3f\n", b.relative_width, b.relative_edge);
            else
                std::printf("| %s | %.1f | %.3f | %.1f | %.3f | %.4f | %.4f |\n",
                            path.c_str(), b.width, b.relative_width, b.edge,
                            b.relative_edge, b.base, b.top);
        } catch (const Error& e) {  // the others are still measured
            if (captions)
                std::printf("no band\n");
            else
                std::printf("| %s | no band: %s | | | | | |\n", path.c_str(), e.what());
            ++failed;
        }
    }
    return failed > 0 ? 2 : 0;
}
