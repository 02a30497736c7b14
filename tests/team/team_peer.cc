// A process for the team tests: joins the DDS domain, writes one command of robot ROBOT_ID on
// rt/vantage/command with a liveliness lease of LEASE seconds, then waits to be killed.
//   team_peer ROBOT_ID LEASE

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "vantage/team/dds.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: team_peer ROBOT_ID LEASE\n");
    return 2;
  }
  vantage::team::Participant participant;
  vantage::team::TopicQos qos;
  qos.lease = std::atof(argv[2]);
  vantage::team::Writer<vantage::team::CommandMessage> writer(participant, qos);
  vantage::team::CommandMessage m;
  m.command.robot_id = std::atoi(argv[1]);
  // Written until a reader has it, so a late reader still gets one.
  for (int k = 0; k < 600; ++k) {
    if (writer.MatchedReaders() > 0) {
      writer.Write(m);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::seconds(60));
  return 0;
}
