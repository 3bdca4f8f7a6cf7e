// example CONFIG LOOK IN.pfm OUT.pfm: an ocio-tonemap look, adapted to the image, through
// OpenColorIO's CPU processor (scene-linear Rec.709 in, display-linear out)
#include <ocio_tonemap/ocio_tonemap.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace OCIO = OCIO_NAMESPACE;

// PFM: "PF", width height, scale (< 0: little-endian), RGB float rows bottom to top
std::vector<float> read_pfm(const std::string& path, long& width, long& height)
{
    std::ifstream f(path, std::ios::binary);
    std::string magic;
    double scale = 0;
    if (!(f >> magic >> width >> height >> scale) || magic != "PF" || width < 1 || height < 1 || scale >= 0)
        throw std::runtime_error(path + ": not a little-endian RGB PFM");
    f.get();
    std::vector<float> rgb(size_t(width) * height * 3);
    for (long y = height - 1; y >= 0; --y)
        f.read(reinterpret_cast<char*>(&rgb[size_t(y) * width * 3]), std::streamsize(width * 3 * sizeof(float)));
    if (!f)
        throw std::runtime_error(path + ": truncated");
    return rgb;
}

void write_pfm(const std::string& path, const std::vector<float>& rgb, long width, long height)
{
    std::ofstream f(path, std::ios::binary);
    f << "PF\n" << width << " " << height << "\n-1.0\n";
    for (long y = height - 1; y >= 0; --y)
        f.write(reinterpret_cast<const char*>(&rgb[size_t(y) * width * 3]), std::streamsize(width * 3 * sizeof(float)));
    if (!f)
        throw std::runtime_error(path + ": cannot write");
}

int main(int argc, char** argv)
{
    if (argc != 5) {
        std::fprintf(stderr, "usage: example CONFIG LOOK IN.pfm OUT.pfm\n");
        return 2;
    }
    try {
        long width = 0, height = 0;
        std::vector<float> rgb = read_pfm(argv[3], width, height);
        OCIO::PackedImageDesc image(rgb.data(), width, height, 3);

        OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(argv[1]);
        const std::string look = argv[2];
        const double stops = otm::look_exposure(config, look, image);

        // A processor of its own: config_with_image_curve() copies the config with OCIO's
        // processor cache off (with it on, a second getProcessor() for the same transforms returns
        // the same object, with the dynamic value last set on it), and there a look whose curve
        // is the image's own (Histogram adjustment) reads that curve from memory
        OCIO::ConfigRcPtr own = otm::config_with_image_curve(config, look, image);
        OCIO::LookTransformRcPtr transform = OCIO::LookTransform::Create();
        transform->setSrc("Linear Rec.709");
        transform->setDst("Display Linear");
        transform->setLooks(look.c_str());
        OCIO::ConstCPUProcessorRcPtr cpu = own->getProcessor(transform)->getDefaultCPUProcessor();
        if (otm::look_is_adaptive(config, look))
            otm::set_look_exposure(cpu, stops);
        cpu->apply(image);

        write_pfm(argv[4], rgb, width, height);
        std::printf("%s: exposure %.9f stops (ocio_tonemap %s)\n", look.c_str(), stops, otm::version());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "example: %s\n", e.what());
        return 1;
    }
}
