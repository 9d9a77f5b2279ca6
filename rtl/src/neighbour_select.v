// Neighbour selection (nbr): for every robot i of a step, the k nearest other
// robots within a radius, bit-exact with tlm/golden/neighbour_select.cpp:
//
//   dx = x_j - x_i, dy = y_j - y_i              (17 bits signed)
//   d2 = dx^2 + dy^2                            (33 bits unsigned, Q10.22 m^2)
//   in range: j != i and d2 <= limit            (the boundary is in range)
//   limit = radius^2 (30 bits), or 2^33 - 1 when radius_none
//   order: d2, then robot id; count = min(k, in range), k = 0: MaxNeighbours
//
// The robots of a step are one input packet (one beat per robot, TLAST on
// the last); the results one beat per robot, in robot order (TUSER = i,
// TLAST on robot n-1). Two micro-architectures (docs/rtl_neighbour_select.md),
// chosen by GridBits:
//   GridBits = 0: all pairs (rtl/src/neighbour_select_pairs.v), every robot
//     j against every robot i through Lanes distance lanes; robot
//     i = g Lanes + l valid A + 3 + (g + 1) n + l edges after TLAST (edge A).
//   GridBits = G > 0: the spatial grid (rtl/src/neighbour_select_grid.v),
//     robots binned into 2^G x 2^G cells at least the radius wide while
//     they load, then each robot's row walks only the 3 x 3 cells around it;
//     robot i valid A + 3 + sum over m <= i of (1 + c_m), c_m the robots in
//     robot m's 3 x 3 cells (golden::grid_row_pairs), so the latency depends
//     on where the robots are.
// In both a finished row waits only while the output register is full, and
// the next packet is taken from the cycle after the last result was taken.
//
// TDATA: the field tables of neighbour_select (tlm/protocol/axis_fields.cpp,
// docs/interfaces.md), through the generated mrca_axis_fields.vh:
//   s_axis_robot_tdata       x, y (Q5.11 m), max_neighbours (0: all),
//                            neighbour_radius (Q5.11 m, 15 bits), radius_none
//   m_axis_neighbours_tdata  count, then 8 id slots, id0 .. id7 (id0 the
//                            nearest; 0 beyond count)
// MaxNeighbours sorter entries fill the first MaxNeighbours slots; the
// slots past them are 0.
// Parameters are read from the first beat of a packet; beats past NMax are
// taken and dropped. Input TUSER is not used (a robot's id is its place in
// the packet).
//
// Reset: synchronous, active low, on the control registers only (state,
// counters, valid bits); data registers are loaded before they are read.
`default_nettype none
`include "mrca_axis_widths.vh"

module neighbour_select #(
  parameter integer NMax          = 16,  // robots per step, 2..65536
  parameter integer MaxNeighbours = 8,   // sorter entries, 1..8 (the table's id slots)
  parameter integer Lanes         = 1,   // all pairs: robots whose rows run at once, 1..64 (at most NMax)
  parameter integer GridBits      = 0    // 0: all pairs; 1..6: the spatial grid of 2^GridBits cells a side
) (
  input  wire                         aclk,
  input  wire                         aresetn,

  input  wire                         s_axis_robot_tvalid,
  output wire                         s_axis_robot_tready,
  input  wire [`MRCA_NEIGHBOUR_SELECT_ROBOT_W-1:0] s_axis_robot_tdata,
  input  wire [15:0]                  s_axis_robot_tuser,
  input  wire                         s_axis_robot_tlast,

  output wire                         m_axis_neighbours_tvalid,
  input  wire                         m_axis_neighbours_tready,
  output wire [`MRCA_NEIGHBOUR_SELECT_NEIGHBOURS_W-1:0] m_axis_neighbours_tdata,
  output wire [15:0]                  m_axis_neighbours_tuser,
  output wire                         m_axis_neighbours_tlast
);

`include "mrca_axis_fields.vh"

  localparam integer OutWidth = NeighbourSelectNeighboursW;
  localparam integer Slots    = (OutWidth - NeighbourSelectNeighboursId0Lsb) / NeighbourSelectNeighboursId0Span;

  // --- parameter checks: an %Error line, then $finish (Yosys stops at
  // elaboration, simulators at time 0; Verilog-2005 has no $error task)
  generate
    if (MaxNeighbours < 1 || MaxNeighbours > Slots) begin : g_bad_max_neighbours
      initial begin
        $display("%%Error: neighbour_select: MaxNeighbours must be 1..8 (the output's id slots)");
        $finish;
      end
    end
    if (NMax < 2) begin : g_bad_nmax
      initial begin
        $display("%%Error: neighbour_select: NMax must be at least 2");
        $finish;
      end
    end
    if (Lanes < 1 || Lanes > 64 || Lanes > NMax) begin : g_bad_lanes
      initial begin
        $display("%%Error: neighbour_select: Lanes must be 1..64 and at most NMax");
        $finish;
      end
    end
    if (GridBits < 0 || GridBits > 6) begin : g_bad_grid_bits
      initial begin
        $display("%%Error: neighbour_select: GridBits must be 0 (all pairs) or 1..6");
        $finish;
      end
    end
    if (GridBits > 0 && Lanes != 1) begin : g_bad_grid_lanes
      initial begin
        $display("%%Error: neighbour_select: the grid walks one row at a time: Lanes must be 1 when GridBits > 0");
        $finish;
      end
    end
  endgenerate

  generate
    if (GridBits == 0) begin : g_pairs
      neighbour_select_pairs #(.NMax(NMax), .MaxNeighbours(MaxNeighbours), .Lanes(Lanes)) u_pairs (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_robot_tvalid(s_axis_robot_tvalid), .s_axis_robot_tready(s_axis_robot_tready),
        .s_axis_robot_tdata(s_axis_robot_tdata), .s_axis_robot_tuser(s_axis_robot_tuser),
        .s_axis_robot_tlast(s_axis_robot_tlast),
        .m_axis_neighbours_tvalid(m_axis_neighbours_tvalid), .m_axis_neighbours_tready(m_axis_neighbours_tready),
        .m_axis_neighbours_tdata(m_axis_neighbours_tdata), .m_axis_neighbours_tuser(m_axis_neighbours_tuser),
        .m_axis_neighbours_tlast(m_axis_neighbours_tlast)
      );
    end else begin : g_grid
      neighbour_select_grid #(.NMax(NMax), .MaxNeighbours(MaxNeighbours), .GridBits(GridBits)) u_grid (
        .aclk(aclk), .aresetn(aresetn),
        .s_axis_robot_tvalid(s_axis_robot_tvalid), .s_axis_robot_tready(s_axis_robot_tready),
        .s_axis_robot_tdata(s_axis_robot_tdata), .s_axis_robot_tuser(s_axis_robot_tuser),
        .s_axis_robot_tlast(s_axis_robot_tlast),
        .m_axis_neighbours_tvalid(m_axis_neighbours_tvalid), .m_axis_neighbours_tready(m_axis_neighbours_tready),
        .m_axis_neighbours_tdata(m_axis_neighbours_tdata), .m_axis_neighbours_tuser(m_axis_neighbours_tuser),
        .m_axis_neighbours_tlast(m_axis_neighbours_tlast)
      );
    end
  endgenerate

`ifndef SYNTHESIS
  axis_checker #(.DataWidth(OutWidth), .UserWidth(16)) u_neighbours_check (
    .aclk(aclk), .aresetn(aresetn), .tvalid(m_axis_neighbours_tvalid), .tready(m_axis_neighbours_tready),
    .tdata(m_axis_neighbours_tdata), .tuser(m_axis_neighbours_tuser), .tlast(m_axis_neighbours_tlast)
  );
`endif
endmodule

`default_nettype wire
