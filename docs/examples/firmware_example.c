/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * firmware_example.c — the firmware side of RIMU on one page (docs/firmware.md).
 *
 * What a cube's firmware does with RIMU's two C99 headers, runnable on a PC:
 *   1. boots with the weights compiled in from rimu_weights.h (`rimu export --format c-header`);
 *   2. receives an UPLOAD_WEIGHTS command carrying a RIMW blob (`rimu export --format blob`):
 *      COBS-decodes it, checks the packet CRC, checks the blob with rimu_weights_parse() and
 *      answers with an ACK (status, and the blob's CRC-32 as stored);
 *   3. fuses one gyro sample of the six boards into the body frame with the active weights;
 *   4. builds the SENSOR_FRAME packet of that tick and frames it for the UART / USB CDC.
 *
 * Build and run (from the top of the source tree):
 *   rimu weights tests/data/fusion/allan-cube.json --method inverse-variance --out w.json
 *   rimu export w.json --format c-header --out rimu_weights.h
 *   rimu export w.json --format blob --out w.bin
 *   cc -std=c99 -Wall -Wextra -Werror -pedantic-errors -I core/protocol -I . \
 *      docs/examples/firmware_example.c -o firmware_example
 *   ./firmware_example w.bin
 *
 * Exit status: 0 when the blob was accepted, 1 when it was refused (the firmware then keeps its
 * compiled-in weights), 2 when the file cannot be read.
 */
#include <stdio.h>

#include "rimu_protocol.h"
#include "rimu_weights.h"

/* ---- the active weights: compiled in, replaced by an accepted upload ---- */
static float g_weights[RIMU_WBLOB_SENSORS][RIMU_MAX_BOARDS][3];
static uint32_t g_weights_crc = RIMU_WEIGHTS_CRC32;

static void load_compiled_in_weights(void) {
  unsigned s, b, k;
  for (s = 0; s < RIMU_WBLOB_SENSORS; ++s)
    for (b = 0; b < RIMU_WEIGHTS_N_BOARDS; ++b)
      for (k = 0; k < 3u; ++k) g_weights[s][b][k] = rimu_weight(s, b, k);
}

static const char* wblob_error_name(int e) {
  static const char* const names[] = {"OK",          "ERR_ARG",    "ERR_SHORT",   "ERR_MAGIC",
                                      "ERR_VERSION", "ERR_BOARDS", "ERR_SENSORS", "ERR_RESERVED",
                                      "ERR_LENGTH",  "ERR_CRC",    "ERR_VALUE",   "ERR_SUM"};
  return e >= 0 && e <= RIMU_WBLOB_ERR_SUM ? names[e] : "?";
}

/* ---- receiving: COBS decoding of one chunk (the bytes before a 0x00) ----
 * rimu_protocol.h holds the encoder only; a receiver decodes like this. Returns the decoded
 * length, or 0 when the chunk is not valid COBS or does not fit. */
static size_t cobs_decode(const uint8_t* in, size_t n, uint8_t* out, size_t cap) {
  size_t r = 0, w = 0;
  while (r < n) {
    uint8_t code = in[r++], i;
    if (code == 0) return 0;
    for (i = 1; i < code; ++i) {
      if (r >= n || w >= cap) return 0;
      out[w++] = in[r++];
    }
    if (code != 0xFF && r < n) {
      if (w >= cap) return 0;
      out[w++] = 0;
    }
  }
  return w;
}

static uint32_t get_u32(const uint8_t* p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

/* One received packet (already COBS-decoded): check it, run the command, build the ACK.
 * Returns the ACK packet's length (0 when the packet is dropped: bad CRC or length). */
static size_t handle_packet(const uint8_t* pkt, size_t n, uint32_t* dev_seq, uint64_t t_us,
                            uint8_t* ack, size_t ack_cap) {
  uint8_t type, status = RIMU_ACK_UNSUPPORTED, data[4];
  size_t len, data_len = 0;
  uint32_t cmd_seq;
  if (n < RIMU_HEADER_SIZE + RIMU_CRC_SIZE || pkt[0] != RIMU_PROTOCOL_VERSION) return 0;
  len = (size_t)pkt[2] | ((size_t)pkt[3] << 8);
  if (n != RIMU_HEADER_SIZE + len + RIMU_CRC_SIZE) return 0;
  if (rimu_crc32(pkt, n - RIMU_CRC_SIZE) != get_u32(pkt + n - RIMU_CRC_SIZE)) return 0;
  type = pkt[1];
  cmd_seq = get_u32(pkt + 4);
  if (type == RIMU_CMD_UPLOAD_WEIGHTS) {
    rimu_weights w;
    const int e = rimu_weights_parse(pkt + RIMU_HEADER_SIZE, len, &w);
    if (e == RIMU_WBLOB_OK && w.n_boards == RIMU_WEIGHTS_N_BOARDS) {
      unsigned s, b, k;
      for (s = 0; s < RIMU_WBLOB_SENSORS; ++s)
        for (b = 0; b < w.n_boards; ++b)
          for (k = 0; k < 3u; ++k) g_weights[s][b][k] = w.w[s][b][k];
      g_weights_crc = w.crc;
      status = RIMU_ACK_OK;
      rimu_put_u32(data, w.crc); /* ACK data: the CRC-32 of the blob as stored */
      data_len = 4;
      printf("weights: blob accepted, %u boards, CRC-32 0x%08lX (compiled-in header: 0x%08lX)\n",
             (unsigned)w.n_boards, (unsigned long)w.crc, (unsigned long)RIMU_WEIGHTS_CRC32);
    } else {
      status = RIMU_ACK_BAD_ARGUMENT;
      if (e == RIMU_WBLOB_OK)
        printf("weights: blob refused: %u boards, this cube has %u; keeping CRC-32 0x%08lX\n",
               (unsigned)w.n_boards, (unsigned)RIMU_WEIGHTS_N_BOARDS, (unsigned long)g_weights_crc);
      else
        printf("weights: blob refused: RIMU_WBLOB_%s (%d); keeping CRC-32 0x%08lX\n",
               wblob_error_name(e), e, (unsigned long)g_weights_crc);
    }
  }
  return rimu_build_ack(ack, ack_cap, (*dev_seq)++, t_us, type, cmd_seq, status, data, data_len);
}

/* ---- fusion of one gyro sample (docs/fusion.md) --------------------------
 * The reference cube's faces in DEVICE_INFO order +X, -X, +Y, -Y, +Z, -Z: body axis k of board b
 * is its sensor axis kAxis[b][k] with sign kSign[b][k] (the table "R_bs rows" of docs/fusion.md).
 */
static const uint8_t kAxis[6][3] = {{2, 1, 0}, {2, 1, 0}, {0, 2, 1},
                                    {0, 2, 1}, {0, 1, 2}, {0, 1, 2}};
static const int8_t kSign[6][3] = {{1, 1, -1}, {-1, 1, 1}, {1, 1, -1},
                                   {1, -1, 1}, {1, 1, 1},  {1, -1, -1}};
/* LSM6DSM at +-250 dps: 8.75 mdps/LSB (ST lsm6dsm_reg.c, lsm6dsm_from_fs250dps_to_mdps) */
#define GYR_MDPS_PER_LSB 8.75f
#define DEG_TO_RAD 0.017453292519943295f

/* Weighted body-frame rate [rad/s]; boards with the error bit are left out and the weights of
 * the others renormalised. Returns the number of boards used. */
static unsigned fuse_gyro(const rimu_board_raw* boards, unsigned n, float out_rad_s[3]) {
  unsigned b, k, used = 0;
  for (k = 0; k < 3u; ++k) {
    float sum = 0.0f, wsum = 0.0f;
    for (b = 0; b < n; ++b) {
      float rate;
      if (boards[b].status & RIMU_ST_ERROR) continue;
      rate = (float)kSign[b][k] * (float)boards[b].gyr[kAxis[b][k]] * GYR_MDPS_PER_LSB * 1e-3f *
             DEG_TO_RAD;
      sum += g_weights[0][b][k] * rate;
      wsum += g_weights[0][b][k];
    }
    out_rad_s[k] = wsum > 0.0f ? sum / wsum : 0.0f;
  }
  for (b = 0; b < n; ++b) used += (boards[b].status & RIMU_ST_ERROR) ? 0u : 1u;
  return used;
}

int main(int argc, char** argv) {
  static uint8_t blob[RIMU_WBLOB_MAX_SIZE + 1], pkt[RIMU_MAX_PACKET], wire[RIMU_MAX_WIRE],
      rx[RIMU_MAX_PACKET], ack[64];
  static rimu_board_raw boards[6];
  const float body_rate_rad_s[3] = {0.1f, -0.2f, 0.3f};
  uint32_t host_seq = 7, dev_seq = 0;
  size_t n, p, w, a, i;
  unsigned b, k, used;
  float fused[3];
  FILE* f;

  load_compiled_in_weights();
  if (argc != 2) {
    fprintf(stderr, "usage: %s WEIGHTS.bin (from rimu export --format blob)\n", argv[0]);
    return 2;
  }
  f = fopen(argv[1], "rb");
  if (!f) {
    fprintf(stderr, "firmware_example: cannot open %s\n", argv[1]);
    return 2;
  }
  n = fread(blob, 1, sizeof blob, f);
  fclose(f);
  if (n > RIMU_WBLOB_MAX_SIZE) {
    /* a real firmware refuses this in rimu_weights_parse; here it would not fit the packet */
    printf("weights: blob refused: larger than RIMU_WBLOB_MAX_SIZE (%u bytes)\n",
           (unsigned)RIMU_WBLOB_MAX_SIZE);
    return 1;
  }

  /* Host side: the UPLOAD_WEIGHTS command as RIMU Station sends it, on the wire. */
  p = rimu_build_command(pkt, sizeof pkt, host_seq, 0, (uint8_t)RIMU_CMD_UPLOAD_WEIGHTS, blob, n);
  w = rimu_frame_packet(pkt, p, wire, sizeof wire);

  /* Device side: the bytes before the 0x00 are one chunk; decode, check, run, answer. */
  n = cobs_decode(wire, w - 1, rx, sizeof rx);
  a = handle_packet(rx, n, &dev_seq, 1000000u, ack, sizeof ack);
  if (a == 0) {
    printf("command dropped (bad COBS, length or CRC)\n");
    return 1;
  }
  printf("ack: status %u for command 0x%02X seq %lu\n", (unsigned)ack[RIMU_HEADER_SIZE + 5],
         (unsigned)ack[RIMU_HEADER_SIZE], (unsigned long)get_u32(ack + RIMU_HEADER_SIZE + 1));

  /* One 125 Hz tick: every board sees the same body rate, in its own axes, as raw counts. */
  for (b = 0; b < 6u; ++b) {
    for (k = 0; k < 3u; ++k) {
      const float dps = body_rate_rad_s[k] / DEG_TO_RAD * (float)kSign[b][k];
      const float lsb = dps * 1e3f / GYR_MDPS_PER_LSB;
      boards[b].gyr[kAxis[b][k]] = (int16_t)(lsb < 0 ? lsb - 0.5f : lsb + 0.5f);
    }
    boards[b].status = RIMU_ST_GYR_FRESH;
  }
  used = fuse_gyro(boards, 6u, fused);
  printf("fused gyro: %.4f %.4f %.4f rad/s from %u boards\n", (double)fused[0], (double)fused[1],
         (double)fused[2], used);
  boards[2].status = RIMU_ST_ERROR; /* b3 stops answering */
  used = fuse_gyro(boards, 6u, fused);
  printf("fused gyro: %.4f %.4f %.4f rad/s from %u boards\n", (double)fused[0], (double)fused[1],
         (double)fused[2], used);

  p = rimu_build_sensor_frame(pkt, sizeof pkt, dev_seq++, 1008000u, boards, 6u);
  w = rimu_frame_packet(pkt, p, wire, sizeof wire);
  for (i = 0; i + 1 < w && wire[i] != 0; ++i) {
  }
  printf("sensor frame: %lu bytes, %lu on the wire, delimiter only at the end: %s\n",
         (unsigned long)p, (unsigned long)w, i + 1 == w ? "yes" : "no");
  return ack[RIMU_HEADER_SIZE + 5] == RIMU_ACK_OK ? 0 : 1;
}
