#include "aura/Application.h"
#include "aura/Geometry.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "aura/Volume.h"

class Head : public aura::Application {
  void Build(aura::Scene& scene) override {
    auto texture = aura::LoadTexture("data/ct-head.mhd");
    auto volume = std::make_shared<aura::Geometry>("head");
    // The physical box (voxels x spacing), its largest side 2 world units.
    volume->AddShape(std::make_shared<aura::VolumeCube>(aura::VolumeBox(*texture, 2.0f)));
    volume->SetAppearance(std::make_shared<aura::Appearance>());
    volume->GetAppearance()->AddTexture(texture);
    volume->GetAppearance()->SetTransferFunction(
        std::make_shared<aura::TransferFunction>(aura::TransferFunctionPreset("ct-bone")));
    scene.AddGraph(volume);
  }
};
int main(int argc, char** argv) { return aura::Run<Head>(argc, argv); }
