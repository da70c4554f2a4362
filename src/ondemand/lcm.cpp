// LCM's functions that omnibench calls (lcm/lcm.h, lcm/eventlog.h), each forwarding to
// liblcm's own, which the first call loads (omni/ondemand/library.hpp).
#include <lcm/eventlog.h>
#include <lcm/lcm.h>

#include "omni/ondemand/library.hpp"

extern "C" {

lcm_t* lcm_create(const char* provider) {
  static auto* const real = omni::ondemand::lcm().function<decltype(lcm_create)>("lcm_create");
  return real(provider);
}

void lcm_destroy(lcm_t* lcm) {
  static auto* const real = omni::ondemand::lcm().function<decltype(lcm_destroy)>("lcm_destroy");
  real(lcm);
}

int lcm_get_fileno(lcm_t* lcm) {
  static auto* const real = omni::ondemand::lcm().function<decltype(lcm_get_fileno)>("lcm_get_fileno");
  return real(lcm);
}

lcm_subscription_t* lcm_subscribe(lcm_t* lcm, const char* channel, lcm_msg_handler_t handler,
                                  void* userdata) {
  static auto* const real = omni::ondemand::lcm().function<decltype(lcm_subscribe)>("lcm_subscribe");
  return real(lcm, channel, handler, userdata);
}

int lcm_unsubscribe(lcm_t* lcm, lcm_subscription_t* handler) {
  static auto* const real = omni::ondemand::lcm().function<decltype(lcm_unsubscribe)>("lcm_unsubscribe");
  return real(lcm, handler);
}

int lcm_publish(lcm_t* lcm, const char* channel, const void* data, unsigned int datalen) {
  static auto* const real = omni::ondemand::lcm().function<decltype(lcm_publish)>("lcm_publish");
  return real(lcm, channel, data, datalen);
}

int lcm_handle(lcm_t* lcm) {
  static auto* const real = omni::ondemand::lcm().function<decltype(lcm_handle)>("lcm_handle");
  return real(lcm);
}

int lcm_handle_timeout(lcm_t* lcm, int timeout_millis) {
  static auto* const real =
      omni::ondemand::lcm().function<decltype(lcm_handle_timeout)>("lcm_handle_timeout");
  return real(lcm, timeout_millis);
}

int lcm_subscription_set_queue_capacity(lcm_subscription_t* handler, int num_messages) {
  static auto* const real = omni::ondemand::lcm().function<decltype(lcm_subscription_set_queue_capacity)>(
      "lcm_subscription_set_queue_capacity");
  return real(handler, num_messages);
}

lcm_eventlog_t* lcm_eventlog_create(const char* path, const char* mode) {
  static auto* const real =
      omni::ondemand::lcm().function<decltype(lcm_eventlog_create)>("lcm_eventlog_create");
  return real(path, mode);
}

lcm_eventlog_event_t* lcm_eventlog_read_next_event(lcm_eventlog_t* eventlog) {
  static auto* const real =
      omni::ondemand::lcm().function<decltype(lcm_eventlog_read_next_event)>("lcm_eventlog_read_next_event");
  return real(eventlog);
}

void lcm_eventlog_free_event(lcm_eventlog_event_t* event) {
  static auto* const real =
      omni::ondemand::lcm().function<decltype(lcm_eventlog_free_event)>("lcm_eventlog_free_event");
  real(event);
}

int lcm_eventlog_write_event(lcm_eventlog_t* eventlog, lcm_eventlog_event_t* event) {
  static auto* const real =
      omni::ondemand::lcm().function<decltype(lcm_eventlog_write_event)>("lcm_eventlog_write_event");
  return real(eventlog, event);
}

void lcm_eventlog_destroy(lcm_eventlog_t* eventlog) {
  static auto* const real =
      omni::ondemand::lcm().function<decltype(lcm_eventlog_destroy)>("lcm_eventlog_destroy");
  real(eventlog);
}

}  // extern "C"
