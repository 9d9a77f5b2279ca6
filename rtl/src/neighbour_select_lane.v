// One distance lane of neighbour_select: the pairs (i, j) of robot i's row,
// one per cycle, through three stages into a MaxNeighbours-entry insertion
// sorter, and the row's result beat. Both micro-architectures use it: all
// pairs one per lane (neighbour_select_pairs.v), the grid once
// (neighbour_select_grid.v). Bit-exact with tlm/golden/neighbour_select.cpp:
//
//   s1: dx = x_j - x_i, dy = y_j - y_i          (17 bits signed)
//   s2: dx^2, dy^2                              (each < 2^32)
//   s3: d2 = dx^2 + dy^2 (33 bits, Q10.22 m^2); in range: the lane holds a
//       robot, j != i and d2 <= limit (the boundary is in range)
//   sorter: nearest first, ties by robot id; count = min(entries, k), k = 0
//   or k > MaxNeighbours: every entry
//
// IdOrder 0: the caller issues a row's j in rising order (all pairs), so an
// equal distance goes after every held entry without comparing ids (held
// ids are smaller). IdOrder 1: any order (the grid's cell lists); ties
// compare ids.
//
// The caller owns the row's bookkeeping (which pair is valid, the row's
// first, j) and pipelines it beside the lane: s3_valid, s3_first and s3_j
// belong to the pair leaving stage 3, the one the sorter takes when adv.
// `result` is the row's beat if that pair is the row's last (count, ids;
// every other field zero). No reset but the sorter's valid bits: the
// stages carry data only, qualified by the caller's valid pipeline.
`default_nettype none
`include "mrca_axis_widths.vh"

module neighbour_select_lane #(
  parameter integer MaxNeighbours = 8,  // sorter entries, 1..8 (the table's id slots)
  parameter integer IdBits        = 4,  // a robot id
  parameter integer IdOrder       = 0   // 1: compare ids on equal distances
) (
  input  wire                         aclk,
  input  wire                         aresetn,
  input  wire                         adv,        // every stage moves this cycle

  // Stage 0: the pair entering.
  input  wire [15:0]                  xi,         // Q5.11 m, robot i
  input  wire [15:0]                  yi,
  input  wire [15:0]                  xj,         // Q5.11 m, robot j
  input  wire [15:0]                  yj,
  input  wire                         pair_act,   // the lane holds a robot this row
  input  wire                         pair_self,  // j = i
  input  wire [32:0]                  limit,      // radius^2 (Q10.22), or 2^33 - 1

  // Stage 3: the caller's bookkeeping of the pair leaving.
  input  wire                         s3_valid,
  input  wire                         s3_first,   // the row's first pair: start empty
  input  wire [IdBits-1:0]            s3_j,
  input  wire [15:0]                  k,          // the packet's max_neighbours (0: all)

  output wire                         row_act,    // pair_act of the pair leaving
  output wire [`MRCA_NEIGHBOUR_SELECT_NEIGHBOURS_W-1:0] result
);

`include "mrca_axis_fields.vh"

  localparam integer OutWidth = NeighbourSelectNeighboursW;
  localparam integer DBits    = 33;                             // d2 < 2^33
  localparam integer SlotW    = NeighbourSelectNeighboursId0W;  // 16
  // Slot s sits at Id0Lsb + s * Id0Span: the ids are consecutive fields of
  // one size (the packing rules of tlm/protocol/axis_fields.hpp).
  localparam integer SlotLsb  = NeighbourSelectNeighboursId0Lsb;
  localparam integer SlotStep = NeighbourSelectNeighboursId0Span;
  localparam integer Slots    = (OutWidth - SlotLsb) / SlotStep;  // 8: MaxNeighbours <= Slots
  localparam integer CountW   = NeighbourSelectNeighboursCountW;  // 16

`include "mrca_fixed_functions.vh"  // diff17

  // ---------------------------------------------------------------- stages
  reg signed [16:0] s1_dx_q, s1_dy_q;
  reg               s1_self_q, s1_act_q, s2_self_q, s2_act_q, s3_in_q, s3_act_q;
  reg [31:0]        s2_dx2_q, s2_dy2_q;
  reg [DBits-1:0]   s3_d2_q;
  wire signed [33:0] dx2 = s1_dx_q * s1_dx_q;
  wire signed [33:0] dy2 = s1_dy_q * s1_dy_q;
  wire [DBits-1:0]   d2  = {1'b0, s2_dx2_q} + {1'b0, s2_dy2_q};
  wire unused_sign = ^{dx2[33:32], dy2[33:32]};

  always @(posedge aclk) begin
    if (adv) begin
      s1_dx_q   <= diff17(xj, xi);
      s1_dy_q   <= diff17(yj, yi);
      s1_self_q <= pair_self;
      s1_act_q  <= pair_act;
      s2_dx2_q  <= dx2[31:0];
      s2_dy2_q  <= dy2[31:0];
      s2_self_q <= s1_self_q;
      s2_act_q  <= s1_act_q;
      s3_d2_q   <= d2;
      s3_in_q   <= s2_act_q && !s2_self_q && (d2 <= limit);
      s3_act_q  <= s2_act_q;
    end
  end
  assign row_act = s3_act_q;

  // ---------------------------------------------------------------- sorter
  // Entries nearest first; valid entries form a prefix. A new pair goes
  // after every held entry that is nearer (or as near with a smaller id),
  // the rest move down one, the last falls off.
  reg [MaxNeighbours-1:0]        sv_q;
  reg [DBits*MaxNeighbours-1:0]  sd_q;
  reg [IdBits*MaxNeighbours-1:0] sid_q;

  wire [MaxNeighbours-1:0]        base_v = s3_first ? {MaxNeighbours{1'b0}} : sv_q;
  wire [MaxNeighbours-1:0]        ahead;
  wire [MaxNeighbours-1:0]        new_v;
  wire [DBits*MaxNeighbours-1:0]  new_d;
  wire [IdBits*MaxNeighbours-1:0] new_id;

  genvar e;
  generate
    for (e = 0; e < MaxNeighbours; e = e + 1) begin : g_slot
      wire [DBits-1:0]  de = sd_q[DBits*e +: DBits];
      wire [IdBits-1:0] ie = sid_q[IdBits*e +: IdBits];
      if (IdOrder != 0) begin : g_tie
        assign ahead[e] = base_v[e] && ((de < s3_d2_q) || (de == s3_d2_q && ie < s3_j));
      end else begin : g_rising
        assign ahead[e] = base_v[e] && (de <= s3_d2_q);
        wire unused_ie = ^ie;
      end
      if (e == 0) begin : g_head
        wire take_new = s3_in_q && !ahead[0];
        assign new_v[0]            = take_new | base_v[0];
        assign new_d[0 +: DBits]   = take_new ? s3_d2_q : de;
        assign new_id[0 +: IdBits] = take_new ? s3_j : ie;
      end else begin : g_body
        wire take_new  = s3_in_q && !ahead[e] && ahead[e-1];
        wire take_prev = s3_in_q && !ahead[e] && !ahead[e-1];
        assign new_v[e] = take_new | (take_prev ? base_v[e-1] : base_v[e]);
        assign new_d[DBits*e +: DBits] =
            take_new  ? s3_d2_q :
            take_prev ? sd_q[DBits*(e-1) +: DBits] : de;
        assign new_id[IdBits*e +: IdBits] =
            take_new  ? s3_j :
            take_prev ? sid_q[IdBits*(e-1) +: IdBits] : ie;
      end
    end
  endgenerate

  always @(posedge aclk) begin
    if (!aresetn) begin
      sv_q <= {MaxNeighbours{1'b0}};
    end else if (adv && s3_valid) begin
      sv_q <= new_v;
    end
  end
  always @(posedge aclk) begin
    if (adv && s3_valid) begin
      sd_q  <= new_d;
      sid_q <= new_id;
    end
  end

  // ---------------------------------------------------------------- result
  // count = min(entries held, k); k = 0 or k >= MaxNeighbours: every entry.
  localparam [15:0] KSlots = MaxNeighbours[15:0];
  wire [15:0] k_eff = (k == 16'd0 || k > KSlots) ? KSlots : k;
  reg [CountW-1:0] held;
  integer h;
  always @* begin
    held = {CountW{1'b0}};
    for (h = 0; h < MaxNeighbours; h = h + 1) held = held + {{(CountW-1){1'b0}}, new_v[h]};
  end
  wire [CountW-1:0] count = (held < k_eff) ? held : k_eff;

  reg [OutWidth-1:0] beat;
  integer o;
  always @* begin
    beat = {OutWidth{1'b0}};
    beat[NeighbourSelectNeighboursCountLsb +: CountW] = count;
    for (o = 0; o < MaxNeighbours && o < Slots; o = o + 1) begin
      if (o < count) beat[SlotLsb + SlotStep * o +: SlotW] = {{(SlotW-IdBits){1'b0}}, new_id[IdBits*o +: IdBits]};
    end
  end
  assign result = beat;

endmodule

`default_nettype wire
