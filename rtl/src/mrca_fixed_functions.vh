// Fixed-point helper functions shared by the datapath blocks
// (collision_unit.v, neighbour_select_lane.v), so that each is written
// once. `include it inside a module body, once per module.

// The difference of two int16 fields, exact in 17 bits (two's complement).
function automatic [16:0] diff17;
  input [15:0] p;
  input [15:0] q;
  begin
    diff17 = {p[15], p} - {q[15], q};
  end
endfunction
