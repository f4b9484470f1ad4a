#include "aura/Application.h"
#include "aura/Geometry.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Volume.h"

class Head : public aura::Application {
  void Build(aura::Scene& scene) override {
    auto volume = std::make_shared<aura::Geometry>("head");
    volume->AddShape(std::make_shared<aura::VolumeCube>(256, aura::Box(-1, -1, -1, 1, 1, 1)));
    volume->SetAppearance(std::make_shared<aura::Appearance>());
    volume->GetAppearance()->AddTexture(aura::LoadTexture("data/ct-head.mhd"));
    volume->GetAppearance()->SetTransferFunction(
        std::make_shared<aura::TransferFunction>(aura::TransferFunctionPreset("ct-bone")));
    scene.AddGraph(volume);
  }
};
int main(int argc, char** argv) { return aura::Run<Head>(argc, argv); }
