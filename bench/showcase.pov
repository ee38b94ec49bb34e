// The CSG showcase for POV-Ray 3.7: the scene of fixtures/showcase/scene.md, in POV-Ray's own CSG.
// OpenSCAD's [x, y, z] (right-handed, z up) is POV-Ray's <x, z, y> (left-handed, y up): the same image.
// Rendered by bench/showcase_povray.sh (+WT2, no anti-aliasing: one camera ray per pixel).
#version 3.7;

global_settings {
  assumed_gamma 1.0
  max_trace_level 5
  ambient_light rgb 0
}

#default { finish { ambient 0 emission 0 diffuse 1 specular 0 phong 0 } }

// Camera: eye [0,-38,22], center [0,0,3], up [0,0,1], vertical fov 40 degrees.
#declare VerticalFov = 40;
#declare Aspect = image_width / image_height;
camera {
  perspective
  location <0, 22, -38>
  look_at <0, 3, 0>
  sky <0, 1, 0>
  right x * Aspect
  up y
  angle 2 * degrees(atan(tan(radians(VerticalFov / 2)) * Aspect))
}

// Rectangle light: corner [-14,-16,28], u [0,12,0], v [12,0,0] (centre [-8,-10,28]), radiance 12,
// sampled 9 x 9 stratified. Colour L*A/(2*pi) with fade_power 2, fade_distance 1 gives
// albedo*L*A*cos/(pi*r^2) for r >> 1 (see scene.md: POV-Ray's elements are isotropic points).
#declare Radiance = 12;
#declare LightArea = 12 * 12;
light_source {
  <-8, 28, -10>
  color rgb (Radiance * LightArea / (2 * pi))
  area_light <0, 0, 12>, <12, 0, 0>, 9, 9
  jitter
  area_illumination on
  fade_distance 1
  fade_power 2
}

background { rgb 0 }

#declare Grey = texture { pigment { rgb <0.8, 0.8, 0.8> } }

// floor: translate([-30,-30,-1]) cube([60,60,1])
box { <-30, -1, -30>, <30, 0, 30> texture { Grey } }
// back wall: translate([-30,12,0]) cube([60,1,25])
box { <-30, 0, 12>, <30, 25, 13> texture { Grey } }

// dice: (cube(8, center) ∩ sphere(5.2)) minus three r=2.5 cylinders along the axes, at [-9,0,4]
difference {
  intersection {
    box { <-4, -4, -4>, <4, 4, 4> }
    sphere { <0, 0, 0>, 5.2 }
  }
  cylinder { <0, -5, 0>, <0, 5, 0>, 2.5 }
  cylinder { <0, 0, -5>, <0, 0, 5>, 2.5 }
  cylinder { <-5, 0, 0>, <5, 0, 0>, 2.5 }
  translate <-9, 4, 0>
  pigment { rgb <0.8, 0.15, 0.1> }
}

// post: cylinder(h=7, r=2) ∪ sphere(3) at z=9 ∪ a 6x6x1 base, at [1,3,0]
union {
  cylinder { <0, 0, 0>, <0, 7, 0>, 2 }
  sphere { <0, 9, 0>, 3 }
  box { <-3, 0, -3>, <3, 1, 3> }
  translate <1, 0, 3>
  pigment { rgb <0.2, 0.6, 0.25> }
}

// mirror ball: sphere(3.5) minus a r=1.2 hole along x, at [9,-2,3.5]
difference {
  sphere { <0, 0, 0>, 3.5 }
  cylinder { <-4, 0, 0>, <4, 0, 0>, 1.2 }
  translate <9, 3.5, -2>
  pigment { rgb 0 }
  finish { diffuse 0 reflection { rgb <0.9, 0.9, 0.9> } }
}

// ring: cylinder(h=1.5, r=3) minus cylinder(r=2), at [-1,-7,0]
difference {
  cylinder { <0, 0, 0>, <0, 1.5, 0>, 3 }
  cylinder { <0, -1, 0>, <0, 2.5, 0>, 2 }
  translate <-1, 0, -7>
  pigment { rgb <0.85, 0.7, 0.2> }
}
