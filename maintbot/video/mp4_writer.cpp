#include "maintbot/video/mp4_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <cmath>
#include <stdexcept>
#include <string>

#include "maintbot/core/error.hpp"

namespace maintbot::video {
namespace {

std::string av_message(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

}  // namespace

struct Mp4Writer::Impl {
  std::filesystem::path path;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* scale = nullptr;
  bool header_written = false;
  bool finished = false;

  ~Impl() {
    sws_freeContext(scale);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr && format->pb != nullptr) avio_closep(&format->pb);
    avformat_free_context(format);
  }

  // Sends `f` (null: flush) and writes every packet the encoder has ready.
  void encode(const AVFrame* f) {
    int rc = avcodec_send_frame(codec, f);
    if (rc < 0) throw std::runtime_error("video: encoding failed: " + av_message(rc));
    for (;;) {
      rc = avcodec_receive_packet(codec, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
      if (rc < 0) throw std::runtime_error("video: encoding failed: " + av_message(rc));
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(format, packet);
      if (rc < 0) {
        throw InputError({path.string(), 0, 0}, "cannot write the video: " + av_message(rc));
      }
    }
  }
};

Mp4Writer::Mp4Writer(const std::filesystem::path& path, int width, int height, double fps)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = path;
  av_log_set_level(AV_LOG_ERROR);  // libx264 reports its statistics at info level
  if (avformat_alloc_output_context2(&s.format, nullptr, "mp4", path.c_str()) < 0) {
    throw std::runtime_error("video: FFmpeg has no MP4 muxer");
  }
  const AVCodec* encoder = avcodec_find_encoder_by_name("libx264");
  if (encoder == nullptr) encoder = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
  if (encoder == nullptr) throw std::runtime_error("video: FFmpeg has neither H.264 nor MPEG-4");
  codec_ = encoder->name;
  s.codec = avcodec_alloc_context3(encoder);
  const int rate = static_cast<int>(std::lround(fps));
  s.codec->width = width;
  s.codec->height = height;
  s.codec->time_base = AVRational{1, rate};
  s.codec->framerate = AVRational{rate, 1};
  s.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  s.codec->gop_size = 2 * rate;
  if (codec_ == "libx264") {
    av_opt_set(s.codec->priv_data, "preset", "veryfast", 0);
    av_opt_set(s.codec->priv_data, "crf", "23", 0);
  } else {
    s.codec->bit_rate = 6'000'000;
  }
  if ((s.format->oformat->flags & AVFMT_GLOBALHEADER) != 0) {
    s.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  }
  int rc = avcodec_open2(s.codec, encoder, nullptr);
  if (rc < 0) throw std::runtime_error("video: cannot open " + codec_ + ": " + av_message(rc));
  s.stream = avformat_new_stream(s.format, nullptr);
  s.stream->time_base = s.codec->time_base;
  s.stream->avg_frame_rate = s.codec->framerate;
  s.stream->r_frame_rate = s.codec->framerate;
  avcodec_parameters_from_context(s.stream->codecpar, s.codec);
  rc = avio_open(&s.format->pb, path.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) throw InputError({path.string(), 0, 0}, "cannot write the video: " + av_message(rc));
  rc = avformat_write_header(s.format, nullptr);
  if (rc < 0) throw InputError({path.string(), 0, 0}, "cannot write the video: " + av_message(rc));
  s.header_written = true;
  s.frame = av_frame_alloc();
  s.frame->format = AV_PIX_FMT_YUV420P;
  s.frame->width = width;
  s.frame->height = height;
  if (av_frame_get_buffer(s.frame, 0) < 0) throw std::runtime_error("video: out of memory");
  s.packet = av_packet_alloc();
  s.scale = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                           SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (s.scale == nullptr) throw std::runtime_error("video: no RGB to YUV conversion");
}

Mp4Writer::~Mp4Writer() {
  try {
    finish();
  } catch (const std::exception&) {
    // A destructor does not throw; a caller that wants the error calls finish() itself.
  }
}

void Mp4Writer::write(std::span<const std::uint8_t> rgb, int width, int height) {
  Impl& s = *impl_;
  if (width != s.codec->width || height != s.codec->height ||
      rgb.size() != static_cast<std::size_t>(3 * width * height)) {
    throw std::invalid_argument("video: a frame of another size than the video's");
  }
  if (av_frame_make_writable(s.frame) < 0) throw std::runtime_error("video: out of memory");
  const std::uint8_t* planes[] = {rgb.data()};
  const int strides[] = {3 * width};
  sws_scale(s.scale, planes, strides, 0, height, s.frame->data, s.frame->linesize);
  s.frame->pts = frames_++;
  s.encode(s.frame);
}

void Mp4Writer::finish() {
  Impl& s = *impl_;
  if (s.finished || !s.header_written) return;
  s.finished = true;
  s.encode(nullptr);
  const int rc = av_write_trailer(s.format);
  if (rc < 0)
    throw InputError({s.path.string(), 0, 0}, "cannot write the video: " + av_message(rc));
}

}  // namespace maintbot::video
