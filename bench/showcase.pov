// models/showcase.scad for POV-Ray 3.7, in POV-Ray's own CSG; what matches and what only
// approximately is in fixtures/showcase/scene.md. Rendered by bench/showcase_povray.sh (+WT2, no
// anti-aliasing: one camera ray per pixel).
// OpenSCAD's [x, y, z] (right-handed, z up) is POV-Ray's <x, z, y> (left-handed, y up): swapping y
// and z is the change of handedness, so the image is the same.
#version 3.7;

global_settings {
  assumed_gamma 1.0
  max_trace_level 5          // csgkit: --max-depth 5
  ambient_light rgb 0
}

#default { finish { ambient 0 emission 0 diffuse 1 specular 0 phong 0 } }

// Camera: csgkit's reading of $vpt = [0, 5, 12], $vpr = [62, 0, 28], $vpd = 300, $vpf = 22.5
// (src/scene/camera.rs): eye = $vpt + Rz(28)·Ry(0)·Rx(62 − 90)·[0, −300, 0], up = the same
// rotation of [0, 0, 1], vertical field of view 22.5°.
#declare VerticalFov = 22.5;
#declare Aspect = image_width / image_height;
camera {
  perspective
  location <124.35563588325626, 152.84146883576724, -228.87893552061206>
  look_at <0, 12, 5>
  sky <-0.2204035482646266, 0.882947592858927, 0.41451878627752087>
  right x * Aspect
  up y
  angle 2 * degrees(atan(tan(radians(VerticalFov / 2)) * Aspect))
}

// light(type = "rectangle", corner = [-60, -50, 110], u = [0, 40, 0], v = [40, 0, 0], radiance = 15):
// centre [-40, -30, 110], emitting down, sampled 9 x 9 jittered (csgkit --light-samples 9).
// An array of isotropic points in POV-Ray: colour L·A/(2π) with fade_power 2, fade_distance 1 gives
// albedo·L·A·cos θ/(π r²) for r >> 1, as a small Lambertian source does (scene.md).
#declare Radiance = 15;
#declare LightArea = 40 * 40;
light_source {
  <-40, 110, -30>
  color rgb (Radiance * LightArea / (2 * pi))
  area_light <0, 0, 40>, <40, 0, 0>, 9, 9
  jitter
  area_illumination on
  fade_distance 1
  fade_power 2
}

background { rgb 0 }

// Blinn highlights standing in for csgkit's GGX (alpha = roughness²): exponent n = 2/alpha² − 2,
// POV-Ray roughness = 1/n, specular = F0·(n + 8)/8 (the peak of a normalised Blinn lobe).
#macro Highlight(Roughness, F0)
  #local Alpha = Roughness * Roughness;
  #local N = 2 / (Alpha * Alpha) - 2;
  specular F0 * (N + 8) / 8
  roughness 1 / N
#end

// The boolean figure in metal, $tint [0.91, 0.92, 0.92], $roughness 0.25: a rough conductor lit only
// directly in csgkit's whitted mode (no reflection ray), so a tinted highlight here.
difference {
  intersection {
    box { <-15, -15, -15>, <15, 15, 15> }
    sphere { <0, 0, 0>, 20 }
  }
  cylinder { <0, -20, 0>, <0, 20, 0>, 8 }
  cylinder { <0, 0, -20>, <0, 0, 20>, 8 }
  cylinder { <-20, 0, 0>, <20, 0, 0>, 8 }
  translate <0, 15, 0>
  pigment { rgb <0.91, 0.92, 0.92> }
  finish { diffuse 0 Highlight(0.25, 0.915) metallic }
}

// A glossy red torus: rotate_extrude of circle(6) at x = 12, at [-42, 10, 6]; $roughness 0.2.
// The coat (index 1.5, F0 = 0.04) lets (1 − F)² ≈ 0.92 reach the diffuse base.
torus {
  12, 6
  translate <-42, 6, 10>
  pigment { rgb <0.7, 0.08, 0.06> }
  finish { diffuse 0.92 Highlight(0.2, 0.04) }
}

// A twisted square column: linear_extrude(height = 36, twist = 90) square(14, center = true) at
// [40, 18, 0]. At height h the profile is turned by −90°·h/36 (OpenSCAD's clockwise twist), so a
// point is inside when its turn back by +90°·h/36 lies in the square. An isosurface of that
// (POV-Ray has no twisted extrusion), closed by its container at h = 0 and 36.
#declare TwistRate = pi / 2 / 36;
#declare TwistedSquare = function(x, y, z) {
  max(abs(x * cos(y * TwistRate) - z * sin(y * TwistRate)),
      abs(x * sin(y * TwistRate) + z * cos(y * TwistRate))) - 7
}
isosurface {
  function { TwistedSquare(x, y, z) }
  contained_by { box { <-10, 0, -10>, <10, 36, 10> } }
  threshold 0
  accuracy 0.001
  max_gradient 1.1
  translate <40, 0, 18>
  pigment { rgb <0.2, 0.5, 0.25> }
}

// A glass ball, $ior 1.5, no absorption: exact Fresnel split, energy conserved.
sphere {
  <-18, 9, -30>, 9
  material {
    texture {
      pigment { rgbt 1 }
      finish { diffuse 0 reflection { 0, 1 fresnel on } conserve_energy }
    }
    interior { ior 1.5 }
  }
}

// A mirror ball, default tint [0.9, 0.9, 0.9].
sphere {
  <20, 8, -28>, 8
  pigment { rgb 0 }
  finish { diffuse 0 reflection { rgb <0.9, 0.9, 0.9> } }
}

// A glossy cone at the back: cylinder(r1 = 12, r2 = 0, h = 28) at [0, 45, 0], $roughness 0.4.
cone {
  <0, 0, 45>, 12, <0, 28, 45>, 0
  pigment { rgb <0.15, 0.2, 0.6> }
  finish { diffuse 0.92 Highlight(0.4, 0.04) }
}

// The floor: translate([-150, -150, -2]) cube([300, 300, 2]).
box {
  <-150, -2, -150>, <150, 0, 150>
  pigment { rgb <0.8, 0.8, 0.78> }
}
