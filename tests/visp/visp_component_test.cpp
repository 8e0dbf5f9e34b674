// histvs::visp: the conversions are exact and copy nothing; the ViSP
// feature gives the library's bin residuals and Jacobian; vpServo and the
// helper converge in ViSP's own loop (vpImageSimulator, vpSimulatorCamera);
// bad use gets a sentence.
#include <gtest/gtest.h>

#include <visp3/core/vpIoTools.h>
#include <visp3/io/vpImageIo.h>
#include <visp3/robot/vpImageSimulator.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureLuminance.h>
#include <visp3/vs/vpServo.h>

#include <cmath>
#include <string>

#include "histvs/error.hpp"
#include "histvs/matusita.hpp"
#include "histvs/visp/conversions.hpp"
#include "histvs/visp/feature_histogram_grid.hpp"
#include "histvs/visp/servo.hpp"

namespace {

// ViSP's photometric visual servoing example: the Klimt photograph on a
// 0.6 x 0.43 m plane, camera (870, 870, 160, 120), desired camera 1 m away.
struct Scene {
  Scene() {
    std::string images = vpIoTools::getViSPImagesDataPath();
    if (images.empty()) images = "/usr/share/visp-images-data/ViSP-images";
    vpImage<unsigned char> texture;
    vpImageIo::read(texture, vpIoTools::createFilePath(images, "Klimt/Klimt.pgm"));
    vpColVector X[4];
    const double corners[4][2] = {{-0.3, -0.215}, {0.3, -0.215}, {0.3, 0.215}, {-0.3, 0.215}};
    for (int i = 0; i < 4; ++i) X[i] = vpColVector({corners[i][0], corners[i][1], 0.0});
    sim.setInterpolationType(vpImageSimulator::BILINEAR_INTERPOLATION);
    sim.setCleanPreviousImage(true, vpColor::black);
    sim.init(texture, X);
    cdMo[2][3] = 1;
  }
  vpImage<unsigned char> image(const vpHomogeneousMatrix& cMo) {
    vpImage<unsigned char> I(240, 320, 0);
    sim.setCameraPosition(cMo);
    sim.getImage(I, cam);
    return I;
  }
  // The true pose error of a camera at cMo: millimetres and degrees.
  std::pair<double, double> error(const vpHomogeneousMatrix& cMo) const {
    const vpHomogeneousMatrix e = cdMo * cMo.inverse();
    return {e.getTranslationVector().frobeniusNorm() * 1e3,
            vpMath::deg(vpThetaUVector(e.getRotationMatrix()).getTheta())};
  }
  vpImageSimulator sim;
  vpCameraParameters cam{870, 870, 160, 120};
  vpHomogeneousMatrix cdMo;
};

vpHomogeneousMatrix offset(double tx, double ty, double tz, double rx, double ry, double rz) {
  return vpHomogeneousMatrix(tx, ty, tz, vpMath::rad(rx), vpMath::rad(ry), vpMath::rad(rz));
}

template <class F>
void expectMessage(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << needle;
  } catch (const histvs::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(VispConversions, AreExactAndCopyNothing) {
  const vpHomogeneousMatrix M = offset(0.1, -0.2, 1.3, 10, -20, 30);
  const vpHomogeneousMatrix back = histvs::visp::toVisp(histvs::visp::pose(M));
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c) EXPECT_DOUBLE_EQ(back[r][c], M[r][c]);
  vpImage<unsigned char> I(240, 320, 7);
  const histvs::GreyView v = histvs::visp::view(I);
  EXPECT_EQ(v.data, I.bitmap);
  EXPECT_EQ(v.width, 320);
  EXPECT_EQ(v.height, 240);
  const histvs::CameraParameters c = histvs::visp::cameraParameters(vpCameraParameters(870, 860, 160, 120));
  EXPECT_EQ(c.py, 860);
  EXPECT_EQ(histvs::visp::toVisp(c).get_py(), 860);
  histvs::Vector6d v6;
  v6 << 1, 2, 3, 4, 5, 6;
  EXPECT_EQ(histvs::visp::velocity(histvs::visp::toVisp(v6)), v6);
  expectMessage([] { histvs::visp::cameraParameters(vpCameraParameters(870, 870, 160, 120, 0.1, -0.1)); },
                "distortion");
  expectMessage([] { histvs::visp::velocity(vpColVector(5)); }, "6 components");
}

TEST(VispFeature, GivesTheLibrarysBinResidualsAndJacobian) {
  Scene scene;
  const vpImage<unsigned char> Id = scene.image(scene.cdMo), I = scene.image(offset(0.01, -0.02, 0.02, 1, 2, -1) * scene.cdMo);
  vpFeatureHistogramGrid s, s_star;
  for (vpFeatureHistogramGrid* f : {&s, &s_star}) {
    f->init(240, 320, 1.0);
    f->setCameraParameters(scene.cam);
  }
  s.buildFrom(I);
  s_star.buildFrom(Id);
  ASSERT_EQ(s.dimension_s(), 25u * 16u);
  const vpColVector e = s.error(s_star);
  const vpMatrix L = s.interaction();
  Eigen::VectorXd e_ref;
  histvs::RowsX6 J_ref;
  histvs::binResiduals(s.grid(), s_star.grid(), e_ref, &J_ref);
  ASSERT_EQ(e.getRows(), static_cast<unsigned>(e_ref.size()));
  for (unsigned i = 0; i < e.getRows(); ++i) {
    EXPECT_NEAR(e[i], e_ref[static_cast<int>(i)], 1e-12);
    for (unsigned j = 0; j < 6; ++j) EXPECT_NEAR(L[i][j], J_ref(static_cast<int>(i), static_cast<int>(j)), 1e-12);
  }
  EXPECT_GT(e.frobeniusNorm(), 0.01);
}

// vpServo's Gauss-Newton on the feature, from a few centimetres away: with
// the interaction at the current image it ends below 1 mm; at the desired
// image it stops at a few millimetres (this 21 deg field of view makes
// sideways translation and rotation look almost alike), where ViSP's own
// luminance feature, in a second vpServo task, finishes below 0.1 mm.
TEST(VispFeature, VpServoDrivesItToTheGoal) {
  Scene scene;
  vpFeatureLuminance lI, lId;
  for (vpFeatureLuminance* f : {&lI, &lId}) {
    f->init(240, 320, 1.0);
    f->setCameraParameters(scene.cam);
  }
  vpImage<unsigned char> Id = scene.image(scene.cdMo);
  lId.buildFrom(Id);
  for (vpServo::vpServoIteractionMatrixType type : {vpServo::CURRENT, vpServo::DESIRED}) {
    const char* name = type == vpServo::CURRENT ? "current" : "desired";
    vpFeatureHistogramGrid s, s_star;
    for (vpFeatureHistogramGrid* f : {&s, &s_star}) {
      f->init(240, 320, 1.0);
      f->setCameraParameters(scene.cam);
    }
    s_star.buildFrom(Id);
    vpHomogeneousMatrix cMo = offset(0.02, -0.015, 0.03, 2, -1.5, 2) * scene.cdMo;
    s.buildFrom(scene.image(cMo));
    vpServo task;
    task.setServo(vpServo::EYEINHAND_CAMERA);
    task.setInteractionMatrixType(type);
    task.setLambda(10);
    task.addFeature(s, s_star);
    vpSimulatorCamera robot;
    robot.setSamplingTime(0.04);
    robot.setPosition(cMo.inverse());
    for (int it = 0; it < 150; ++it) {
      s.buildFrom(scene.image(cMo));
      robot.setVelocity(vpRobot::CAMERA_FRAME, task.computeControlLaw());
      cMo = robot.getPosition().inverse();
    }
    const auto [t, r] = scene.error(cMo);
    EXPECT_LT(t, type == vpServo::CURRENT ? 1.0 : 5.0) << name;
    EXPECT_LT(r, type == vpServo::CURRENT ? 0.1 : 0.3) << name;
    vpImage<unsigned char> I = scene.image(cMo);
    lI.buildFrom(I);
    vpServo finish;
    finish.setServo(vpServo::EYEINHAND_CAMERA);
    finish.setInteractionMatrixType(vpServo::DESIRED);
    finish.setLambda(10);
    finish.addFeature(lI, lId);
    for (int it = 0; it < 100; ++it) {
      I = scene.image(cMo);
      lI.buildFrom(I);
      robot.setVelocity(vpRobot::CAMERA_FRAME, finish.computeControlLaw());
      cMo = robot.getPosition().inverse();
    }
    const auto [tf, rf] = scene.error(cMo);
    EXPECT_LT(tf, 0.1) << name;
    EXPECT_LT(rf, 0.01) << name;
  }
}

TEST(VispServo, TheHelperRunsTheWholeMethodFromTheExamplesPose) {
  Scene scene;
  histvs::visp::Servo servo("kernel-photometric", scene.cam, scene.image(scene.cdMo), 1.0);
  // ViSP's example pose: cMo = (0, 0, 1.2 m, 15, -5, 20 deg), 360 mm and 25 deg away.
  vpHomogeneousMatrix cMo = offset(0, 0, 1.2, 15, -5, 20);
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.04);
  robot.setPosition(cMo.inverse());
  while (!servo.finished()) {
    robot.setVelocity(vpRobot::CAMERA_FRAME, servo.computeControlLaw(scene.image(cMo)));
    cMo = robot.getPosition().inverse();
  }
  const auto [t, r] = scene.error(cMo);
  EXPECT_LT(t, 0.1) << servo.lastStep().message;
  EXPECT_LT(r, 0.01);
  EXPECT_EQ(servo.servo().stage(), 1);
}

TEST(VispComponent, BadUseGetsASentence) {
  Scene scene;
  vpFeatureHistogramGrid s;
  expectMessage([&] { s.interaction(); }, "init");
  s.init(240, 320, 1.0);
  s.setCameraParameters(scene.cam);
  expectMessage([&] { s.interaction(); }, "buildFrom");
  s.buildFrom(scene.image(scene.cdMo));
  vpFeatureLuminance luminance;
  expectMessage([&] { s.error(luminance); }, "vpFeatureHistogramGrid");
  expectMessage([&] { s.set_Z(-1); }, "-1");
  histvs::visp::Servo servo("kernel-photometric", scene.cam, scene.image(scene.cdMo), 1.0);
  expectMessage([&] { servo.computeControlLaw(vpImage<unsigned char>(100, 100, 0)); }, "100 x 100");
  expectMessage([&] { histvs::visp::Servo("fastest", scene.cam, scene.image(scene.cdMo), 1.0); }, "fastest");
}
