#include "eval/report/paper_figures.h"

namespace whiteout::eval::report {

std::string PaperFiguresJson() {
  // Table I means; Table II rows; the appendix's odometry means (lidar SE(3), radar SE(2)).
  return R"({"table1":{"lidar-to-lidar":[0.032,0.039,0.042],)"
         R"("radar-to-radar":[0.060,0.074,0.237],"radar-to-lidar":[0.070,0.124,0.148]},)"
         R"("table2":{"lidar-to-lidar":[3.6,3.0,86.4],"radar-to-radar":[5.3,5.1,5.6],)"
         R"("radar-to-lidar":[null,5.1,86.4]},)"
         R"("odometry":{"lidar":[0.54,0.16],"radar":[2.02,0.58]}})";
}

}  // namespace whiteout::eval::report
