/* SPDX-License-Identifier: GPL-3.0-or-later
 * Proves that rimu_protocol.h is plain C99 (this file is compiled with
 * -std=c99 -pedantic -Werror and linked without libc beyond startup) and that
 * its encoder produces the bytes docs/protocol.md shows. */
#include "protocol/rimu_protocol.h"

static int expect(int cond) { return cond ? 0 : 1; }

int main(void) {
  int bad = 0;
  size_t i, n, w;
  uint8_t pkt[RIMU_MAX_PACKET], wire[RIMU_MAX_WIRE];
  rimu_board_raw b[1];
  static const uint8_t check[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  /* The worked example of docs/protocol.md: one board, seq 1, t = 8000 us. */
  static const uint8_t expected_wire[] = {
      0x04, 0x01, 0x02, 0x16, 0x02, 0x01, 0x01, 0x01, 0x03, 0x40, 0x1F, 0x01, 0x01, 0x01, 0x01,
      0x01, 0x03, 0x01, 0x64, 0x04, 0x9C, 0xFF, 0x0A, 0x0B, 0x10, 0x27, 0xF0, 0xD8, 0x01, 0x02,
      0x03, 0x04, 0x05, 0x06, 0x01, 0x01, 0x07, 0x02, 0x0F, 0xC1, 0x16, 0xD3, 0x5F, 0x00};
  bad |= expect(rimu_crc32(check, 9) == 0xCBF43926u);
  b[0].gyr[0] = 100;
  b[0].gyr[1] = -100;
  b[0].gyr[2] = 10;
  b[0].acc[0] = 10000;
  b[0].acc[1] = -10000;
  b[0].acc[2] = 0x0201;
  b[0].mag[0] = 0x0403;
  b[0].mag[1] = 0x0605;
  b[0].mag[2] = 0;
  b[0].temp = 512;
  b[0].status = 0x0F;
  n = rimu_build_sensor_frame(pkt, sizeof pkt, 1u, 8000u, b, 1u);
  bad |= expect(n == RIMU_HEADER_SIZE + 1u + RIMU_SENSOR_FRAME_BOARD_SIZE + RIMU_CRC_SIZE);
  w = rimu_frame_packet(pkt, n, wire, sizeof wire);
  bad |= expect(w == sizeof expected_wire);
  for (i = 0; i < w && i < sizeof expected_wire; ++i) bad |= expect(wire[i] == expected_wire[i]);
  for (i = 0; i + 1 < w; ++i) bad |= expect(wire[i] != 0); /* COBS: no zero inside */
  bad |= expect(wire[w - 1] == 0);
  /* Out-of-range arguments are refused, never overflow. */
  bad |= expect(rimu_build_sensor_frame(pkt, sizeof pkt, 0, 0, b, 0u) == 0);
  bad |= expect(rimu_build_sensor_frame(pkt, sizeof pkt, 0, 0, b, 17u) == 0);
  bad |= expect(rimu_build_sensor_frame(pkt, 10, 0, 0, b, 1u) == 0);
  bad |= expect(rimu_frame_packet(pkt, n, wire, n) == 0);
  {
    /* The fusion weight blob reader on a one-board blob (weights all 1.0f):
     * accepted as written, refused with any single byte changed. */
    uint8_t blob[RIMU_WBLOB_SIZE(1)];
    rimu_weights wt;
    size_t k;
    for (k = 0; k < sizeof blob; ++k) blob[k] = 0;
    blob[0] = 'R';
    blob[1] = 'I';
    blob[2] = 'M';
    blob[3] = 'W';
    rimu_put_u16(blob + 4, (uint16_t)RIMU_WBLOB_VERSION);
    rimu_put_u16(blob + 6, 1u);
    blob[8] = (uint8_t)RIMU_WBLOB_SENSORS;
    for (k = 0; k < 9u; ++k) rimu_put_f32(blob + RIMU_WBLOB_HEADER_SIZE + 4u * k, 1.0f);
    rimu_put_u32(blob + sizeof blob - 4u, rimu_crc32(blob, sizeof blob - 4u));
    bad |= expect(sizeof blob == 52u);
    bad |= expect(rimu_weights_parse(blob, sizeof blob, &wt) == RIMU_WBLOB_OK);
    bad |= expect(wt.n_boards == 1u && wt.w[2][0][2] == 1.0f && wt.w[0][1][0] == 0.0f);
    bad |= expect(rimu_weights_parse(blob, sizeof blob - 1u, &wt) == RIMU_WBLOB_ERR_SHORT);
    bad |= expect(rimu_weights_parse(0, sizeof blob, &wt) == RIMU_WBLOB_ERR_ARG);
    bad |= expect(rimu_weights_parse(blob, 3u, &wt) == RIMU_WBLOB_ERR_SHORT);
    for (k = 0; k < sizeof blob; ++k) {
      blob[k] ^= 0x01u;
      bad |= expect(rimu_weights_parse(blob, sizeof blob, &wt) != RIMU_WBLOB_OK);
      blob[k] ^= 0x01u;
    }
    bad |= expect(rimu_weights_parse(blob, sizeof blob, &wt) == RIMU_WBLOB_OK);
  }
  return bad;
}
