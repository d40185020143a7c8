// ~get_loggers / ~set_logger_level without rosconsole's backend (logger_services.h).
#include "uav_relay_planner/ros/logger_services.h"

#include <log4cxx/level.h>
#include <log4cxx/logger.h>
#include <log4cxx/logmanager.h>
#include <log4cxx/spi/loggerrepository.h>
#include <ros/service_manager.h>
#include <roscpp/GetLoggers.h>
#include <roscpp/SetLoggerLevel.h>

#include <algorithm>
#include <cctype>
#include <string>

namespace uav_relay_planner {
namespace ros_bridge {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string level_name(const log4cxx::LoggerPtr& logger) {
  const log4cxx::LevelPtr level = logger->getEffectiveLevel();
  if (!level) return "info";
  std::string name;
  level->toString(name);
  return lower(name);
}

bool get_loggers(roscpp::GetLoggers::Request&, roscpp::GetLoggers::Response& res) {
  // The repository is log4cxx's: borrowed, never owned (no shared_ptr around it).
  log4cxx::spi::LoggerRepository* repo = log4cxx::Logger::getRootLogger()->getLoggerRepository();
  if (!repo) return false;
  for (const log4cxx::LoggerPtr& logger : repo->getCurrentLoggers()) {
    if (!logger) continue;
    roscpp::Logger l;
    logger->getName(l.name);
    l.level = level_name(logger);
    res.loggers.push_back(l);
  }
  return true;
}

bool set_logger_level(roscpp::SetLoggerLevel::Request& req, roscpp::SetLoggerLevel::Response&) {
  const std::string level = lower(req.level);
  log4cxx::LevelPtr to;
  if (level == "debug") to = log4cxx::Level::getDebug();
  else if (level == "info") to = log4cxx::Level::getInfo();
  else if (level == "warn") to = log4cxx::Level::getWarn();
  else if (level == "error") to = log4cxx::Level::getError();
  else if (level == "fatal") to = log4cxx::Level::getFatal();
  else return false;  // as roscpp's: an unknown level fails the call
  log4cxx::Logger::getLogger(req.logger)->setLevel(to);
  ros::console::notifyLoggerLevelsChanged();
  return true;
}

}  // namespace

std::vector<ros::ServiceServer> replace_logger_services() {
  std::vector<ros::ServiceServer> servers;
  for (const char* name : {"get_loggers", "set_logger_level"})
    ros::ServiceManager::instance()->unadvertiseService(ros::names::resolve(std::string("~") + name));
  ros::NodeHandle own(ros::names::resolve("~"));  // the node's own ~get_loggers
  servers.push_back(own.advertiseService("get_loggers", &get_loggers));
  servers.push_back(own.advertiseService("set_logger_level", &set_logger_level));
  return servers;
}

}  // namespace ros_bridge
}  // namespace uav_relay_planner
