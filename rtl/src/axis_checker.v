// AXI4-Stream rules on one channel, checked in simulation: a violation prints
// an %Error line and $stop's (Verilator aborts the model, so the test stops;
// Icarus under vvp -n ends the run):
//   - once TVALID is high without TREADY, TVALID stays high and TDATA, TUSER
//     and TLAST stay stable until the beat is taken (AXI4-Stream 2.2.1);
//   - out of reset, TVALID and TREADY are never X (4-state simulators).
// Plain Verilog-2005 (no SystemVerilog assertions), so Icarus Verilog runs it.
// No %m in the messages: with it a Verilated model registers scopes, and the
// bridge's models then hung at exit (the scheduler model's destructor
// waiting in Verilator's scope registry; the bridge copies models as bytes,
// rtl/bridge/verilated_pins.hpp).
// A block instantiates one per output channel inside `ifndef SYNTHESIS, so
// that synthesis never sees it; its body is empty under SYNTHESIS too.
`default_nettype none

module axis_checker #(
  parameter integer DataWidth = 8,
  parameter integer UserWidth = 16
) (
  input wire                 aclk,
  input wire                 aresetn,
  input wire                 tvalid,
  input wire                 tready,
  input wire [DataWidth-1:0] tdata,
  input wire [UserWidth-1:0] tuser,
  input wire                 tlast
);

`ifndef SYNTHESIS
  reg                 stall_q;  // last edge: TVALID high, TREADY low
  reg [DataWidth-1:0] data_q;
  reg [UserWidth-1:0] user_q;
  reg                 last_q;

  always @(posedge aclk) begin
    if (!aresetn) begin
      stall_q <= 1'b0;
    end else begin
      // The XOR of the two is X when either is (=== compares X literally);
      // 2-state simulators never see X.
      if (^{tvalid, tready} === 1'bx) begin
        $display("%%Error: axis_checker: TVALID or TREADY is X");
        $stop;
      end
      if (stall_q && !tvalid) begin
        $display("%%Error: axis_checker: TVALID dropped before TREADY");
        $stop;
      end
      if (stall_q && !(tdata == data_q && tuser == user_q && tlast == last_q)) begin
        $display("%%Error: axis_checker: TDATA/TUSER/TLAST changed while stalled");
        $stop;
      end
      stall_q <= tvalid && !tready;
    end
    // Datapath copies: compared only while stall_q, so no reset.
    data_q <= tdata;
    user_q <= tuser;
    last_q <= tlast;
  end
`else
  wire unused = ^{aclk, aresetn, tvalid, tready, tdata, tuser, tlast};
`endif

endmodule

`default_nettype wire
