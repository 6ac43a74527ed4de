#include "common/eval/step_csv.h"

#include <cstdio>

namespace truav::eval {

const char* StepCsvHeader() {
  return "episode,step,time_s,tilt_rad,x_m,y_m,z_m,vx_w_m_s,vy_w_m_s,vz_w_m_s,u_m_s,v_m_s,w_m_s,"
         "roll_rad,pitch_rad,yaw_rad,p_rad_s,q_rad_s,r_rad_s,a1,a2,a3,a4,t1_n,t2_n,t3_n,t4_n,"
         "reward";
}

void WriteStepCsvRow(std::ostream& out, uint64_t episode_id, const sim::Snapshot& s,
                     double reward) {
  char buf[1024];
  int n = std::snprintf(buf, sizeof buf, "%llu,%d,%.4f,%.6g",
                        static_cast<unsigned long long>(episode_id), s.step, s.time_s, s.tilt_rad);
  auto add3 = [&](const Eigen::Vector3d& v) {
    n += std::snprintf(buf + n, sizeof buf - n, ",%.6g,%.6g,%.6g", v.x(), v.y(), v.z());
  };
  add3(s.position_W);
  add3(s.velocity_W);
  add3(s.velocity_B);
  add3(s.euler_rad);
  add3(s.rates_B);
  for (double a : s.action) n += std::snprintf(buf + n, sizeof buf - n, ",%.6g", a);
  for (double t : s.thrust_n) n += std::snprintf(buf + n, sizeof buf - n, ",%.6g", t);
  std::snprintf(buf + n, sizeof buf - n, ",%.6g\n", reward);
  out << buf;
}

}  // namespace truav::eval
