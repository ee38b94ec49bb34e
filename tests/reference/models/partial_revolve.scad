// A third of a revolved square with a round tunnel: genus 1. By Pappus the volume is
// (2π/3) · (2 · 1.5 − π · 0.3² · 1.5) = (2π/3) · (3 − 0.135π).
rotate_extrude(angle = 120) translate([1, 0]) difference() {
    square([1, 2]);
    translate([0.5, 1]) circle(r = 0.3);
}
