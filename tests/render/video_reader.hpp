// Render tests: a video file read back with FFmpeg's demuxer and decoder, independently of
// the writer: its size, codec, stated duration and every frame as RGB.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "render/image.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

namespace decant::render::test {

struct DecodedVideo {
  int width = 0, height = 0;
  double duration = 0;  // s, as the container states it
  std::string codec;
  std::vector<Image> frames;
};

// Every frame of the file's video stream, decoded and converted back to RGB.
inline DecodedVideo decode_video(const std::string& path) {
  DecodedVideo out;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0) throw std::runtime_error("cannot open " + path);
  if (avformat_find_stream_info(format, nullptr) < 0) throw std::runtime_error("no stream info in " + path);
  const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (index < 0) throw std::runtime_error("no video stream in " + path);
  const AVStream* stream = format->streams[index];
  const AVCodec* codec = avcodec_find_decoder(stream->codecpar->codec_id);
  AVCodecContext* context = avcodec_alloc_context3(codec);
  avcodec_parameters_to_context(context, stream->codecpar);
  context->thread_count = 1;
  if (avcodec_open2(context, codec, nullptr) < 0) throw std::runtime_error("cannot open the decoder");
  out.width = context->width;
  out.height = context->height;
  out.codec = codec->name;
  out.duration = static_cast<double>(format->duration) / AV_TIME_BASE;
  SwsContext* scaler = sws_getContext(out.width, out.height, context->pix_fmt, out.width, out.height, AV_PIX_FMT_RGB24,
                                      SWS_BICUBIC, nullptr, nullptr, nullptr);
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  auto receive = [&] {
    while (avcodec_receive_frame(context, frame) == 0) {
      Image image(out.width, out.height);
      std::uint8_t* rows[1] = {image.rgb.data()};
      const int stride[1] = {3 * out.width};
      sws_scale(scaler, frame->data, frame->linesize, 0, out.height, rows, stride);
      out.frames.push_back(std::move(image));
    }
  };
  while (av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == index) {
      avcodec_send_packet(context, packet);
      receive();
    }
    av_packet_unref(packet);
  }
  avcodec_send_packet(context, nullptr);
  receive();
  av_frame_free(&frame);
  av_packet_free(&packet);
  sws_freeContext(scaler);
  avcodec_free_context(&context);
  avformat_close_input(&format);
  return out;
}

}  // namespace decant::render::test
