#include "scene/jpeg_decode.hpp"

#include <jpeglib.h>

#include <csetjmp>
#include <cstdio>  // jpeglib.h needs FILE and size_t declared first

namespace clshade {

namespace {

// libjpeg reports a fatal error through error_exit, which must not return: it jumps back to
// decode_jpeg's setjmp with the message saved. Only C frames (libjpeg's) lie between, and
// decode_jpeg declares every C++ object before setjmp, so the jump skips no destructor.
struct JpegErrors {
    jpeg_error_mgr manager;  // first, so that libjpeg's pointer to it is a pointer to this
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void jump_on_error(j_common_ptr info) {
    auto* errors = reinterpret_cast<JpegErrors*>(info->err);
    errors->manager.format_message(info, errors->message);
    std::longjmp(errors->jump, 1);
}

// Warnings and trace messages would go to stderr; a texture's decode stays quiet.
void ignore_message(j_common_ptr) {}

}  // namespace

bool is_jpeg(const std::vector<unsigned char>& bytes) {
    return bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff;
}

bool decode_jpeg(const std::vector<unsigned char>& bytes, uint64_t max_pixels, Rgba8Image& out,
                 std::string& error) {
    jpeg_decompress_struct info;
    JpegErrors errors;
    info.err = jpeg_std_error(&errors.manager);
    errors.manager.error_exit = jump_on_error;
    errors.manager.output_message = ignore_message;
    errors.message[0] = '\0';
    out = {};
    if (setjmp(errors.jump)) {
        error = errors.message;
        jpeg_destroy_decompress(&info);
        out = {};
        return false;
    }
    jpeg_create_decompress(&info);
    jpeg_mem_src(&info, bytes.data(), static_cast<unsigned long>(bytes.size()));
    jpeg_read_header(&info, TRUE);
    const uint64_t pixels = uint64_t(info.image_width) * info.image_height;
    if (info.image_width == 0 || info.image_height == 0 || pixels > max_pixels) {
        error = std::to_string(info.image_width) + " x " + std::to_string(info.image_height) +
                " pixels is more than " + std::to_string(max_pixels);
        jpeg_destroy_decompress(&info);
        return false;
    }
    info.out_color_space = JCS_EXT_RGBA;  // libjpeg-turbo's extension: alpha filled with 255
    jpeg_start_decompress(&info);
    out.width = info.output_width;
    out.height = info.output_height;
    out.rgba.assign(size_t(out.width) * out.height * 4, 0);
    while (info.output_scanline < info.output_height) {
        JSAMPROW row = out.rgba.data() + size_t(info.output_scanline) * out.width * 4;
        jpeg_read_scanlines(&info, &row, 1);
    }
    jpeg_finish_decompress(&info);
    jpeg_destroy_decompress(&info);
    return true;
}

}  // namespace clshade
