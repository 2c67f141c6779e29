// SPDX-License-Identifier: GPL-3.0-or-later
// The NUCLEO-F446RE port's sensor drivers (firmware/drivers) against
// register-level fakes of the chips: each fake holds the chip's register
// file and answers SPI transfers as its datasheet says (first byte RW bit +
// address, auto-increment only where the chip does it, the LSM303AGR's 3-wire
// default), so a driver that sets a wrong bit, reads the wrong address or
// relies on behaviour the chip does not have fails here. And the STIM300
// receiver against datagrams from the host's STIM300 encoder.
#include <QTest>

#include <array>
#include <map>
#include <vector>

#include "lsm303agr.h"
#include "lsm6dsm.h"
#include "protocol/Stim300.h"
#include "stim300_uart.h"

namespace {

// One chip on the bus.
struct FakeChip {
  std::array<uint8_t, 128> reg{};
  std::vector<std::pair<uint8_t, uint8_t>> writes;  // (address, value) in order
  virtual ~FakeChip() = default;
  virtual bool autoIncrement() const = 0;
  virtual bool misoConnected() const { return true; }
  virtual void written(uint8_t addr, uint8_t v) { reg[addr] = v; }
  void transfer(const uint8_t* tx, uint8_t* rx, size_t n) {
    rx[0] = 0xFF;
    uint8_t addr = tx[0] & 0x7F;
    const bool read = tx[0] & 0x80;
    for (size_t i = 1; i < n; ++i) {
      if (read) {
        rx[i] = misoConnected() ? reg[addr] : 0xFF;  // 3-wire: nothing on MISO
      } else {
        rx[i] = 0xFF;
        writes.emplace_back(addr, tx[i]);
        written(addr, tx[i]);
      }
      if (autoIncrement()) addr = uint8_t((addr + 1) & 0x7F);
    }
  }
};

// LSM6DSM: WHO_AM_I 0x6A, CTRL3_C reset value 0x04 (IF_INC), SW_RESET
// clears itself and resets the control registers.
struct FakeLsm6dsm : FakeChip {
  FakeLsm6dsm() { reset(); }
  void reset() {
    reg.fill(0);
    reg[LSM6DSM_WHO_AM_I] = LSM6DSM_WHO_AM_I_VALUE;
    reg[LSM6DSM_CTRL3_C] = LSM6DSM_CTRL3_C_IF_INC;
  }
  bool autoIncrement() const override { return reg[LSM6DSM_CTRL3_C] & LSM6DSM_CTRL3_C_IF_INC; }
  void written(uint8_t addr, uint8_t v) override {
    if (addr == LSM6DSM_CTRL3_C && (v & LSM6DSM_CTRL3_C_SW_RESET)) {
      const uint8_t inc = v & LSM6DSM_CTRL3_C_IF_INC;
      reset();
      reg[LSM6DSM_CTRL3_C] = inc | LSM6DSM_CTRL3_C_IF_INC;
      return;
    }
    reg[addr] = v;
  }
};

// LSM303AGR magnetometer: 3-wire SPI until 4WSPI is set; no auto-increment
// assumed (the driver reads one register per transfer).
struct FakeLsm303agr : FakeChip {
  FakeLsm303agr() { reset(); }
  void reset() {
    reg.fill(0);
    reg[LSM303AGR_WHO_AM_I_M] = LSM303AGR_WHO_AM_I_M_VALUE;
    reg[LSM303AGR_CFG_REG_A_M] = 0x03;  // idle after power-on
  }
  bool autoIncrement() const override { return false; }
  bool misoConnected() const override { return reg[LSM303AGR_CFG_REG_C_M] & LSM303AGR_C_4WSPI; }
  void written(uint8_t addr, uint8_t v) override {
    if (addr == LSM303AGR_CFG_REG_A_M && (v & LSM303AGR_A_SOFT_RST)) {
      reset();
      return;
    }
    reg[addr] = v;
  }
};

struct FakeBus {
  std::map<unsigned, FakeChip*> chips;
  rimu_spi_bus bus{this, &FakeBus::xfer};
  static void xfer(void* ctx, unsigned cs, const uint8_t* tx, uint8_t* rx, size_t n) {
    auto* self = static_cast<FakeBus*>(ctx);
    auto it = self->chips.find(cs);
    if (it == self->chips.end()) {
      for (size_t i = 0; i < n; ++i) rx[i] = 0xFF;  // nobody there: pulled-up MISO
      return;
    }
    it->second->transfer(tx, rx, n);
  }
};

void put16(std::array<uint8_t, 128>& r, uint8_t addr, int16_t v) {
  r[addr] = uint8_t(uint16_t(v));
  r[addr + 1] = uint8_t(uint16_t(v) >> 8);
}

}  // namespace

class TestFirmwareDrivers : public QObject {
  Q_OBJECT

 private slots:
  void lsm6dsmConfiguresRangesAndRate() {
    FakeLsm6dsm chip;
    FakeBus b;
    b.chips[3] = &chip;
    lsm6dsm d;
    QCOMPARE(lsm6dsm_init(&d, &b.bus, 3, 4, 250, LSM6DSM_ODR_208HZ), RIMU_DRV_OK);
    QCOMPARE(int(chip.reg[LSM6DSM_CTRL3_C]), int(LSM6DSM_CTRL3_C_BDU | LSM6DSM_CTRL3_C_IF_INC));
    QCOMPARE(int(chip.reg[LSM6DSM_CTRL1_XL]), 0x58);  // ODR 0101, FS_XL 10 (+-4 g)
    QCOMPARE(int(chip.reg[LSM6DSM_CTRL2_G]), 0x50);   // ODR 0101, FS_G 00 (250 dps)
    struct Range {
      uint8_t g;
      uint16_t dps;
      uint8_t xl, gy;
    };
    for (const Range r : {Range{2, 125, 0x50, 0x52}, Range{16, 500, 0x54, 0x54},
                          Range{8, 1000, 0x5C, 0x58}, Range{4, 2000, 0x58, 0x5C}}) {
      QCOMPARE(lsm6dsm_set_range(&d, r.g, r.dps, LSM6DSM_ODR_208HZ), RIMU_DRV_OK);
      QCOMPARE(int(chip.reg[LSM6DSM_CTRL1_XL]), int(r.xl));
      QCOMPARE(int(chip.reg[LSM6DSM_CTRL2_G]), int(r.gy));
    }
    QCOMPARE(lsm6dsm_set_range(&d, 3, 250, LSM6DSM_ODR_208HZ), RIMU_DRV_ERR_RANGE);
    QCOMPARE(lsm6dsm_set_range(&d, 4, 300, LSM6DSM_ODR_208HZ), RIMU_DRV_ERR_RANGE);
    QCOMPARE(lsm6dsm_acc_mg_per_lsb(8), 0.244f);
    QCOMPARE(lsm6dsm_gyr_mdps_per_lsb(125), 4.375f);
    QCOMPARE(lsm6dsm_gyr_mdps_per_lsb(42), 0.0f);
  }

  void lsm6dsmReadsTheOutputRegisters() {
    FakeLsm6dsm chip;
    FakeBus b;
    b.chips[0] = &chip;
    lsm6dsm d;
    QCOMPARE(lsm6dsm_init(&d, &b.bus, 0, 4, 250, LSM6DSM_ODR_208HZ), RIMU_DRV_OK);
    put16(chip.reg, LSM6DSM_OUT_TEMP_L, 512);
    const int16_t g[3] = {100, -200, 32767}, a[3] = {-32768, 8192, 3};
    for (int k = 0; k < 3; ++k) {
      put16(chip.reg, uint8_t(LSM6DSM_OUTX_L_G + 2 * k), g[k]);
      put16(chip.reg, uint8_t(LSM6DSM_OUTX_L_XL + 2 * k), a[k]);
    }
    chip.reg[LSM6DSM_STATUS_REG] = LSM6DSM_STATUS_GDA | LSM6DSM_STATUS_XLDA;
    rimu_board_raw r{};
    r.status = RIMU_ST_MAG_FRESH | RIMU_ST_ERROR;  // the magnetometer's bit stays; error clears
    QCOMPARE(lsm6dsm_read(&d, &r), RIMU_DRV_OK);
    QCOMPARE(r.temp, int16_t(512));
    for (int k = 0; k < 3; ++k) {
      QCOMPARE(r.gyr[k], g[k]);
      QCOMPARE(r.acc[k], a[k]);
    }
    QCOMPARE(int(r.status), int(RIMU_ST_GYR_FRESH | RIMU_ST_ACC_FRESH | RIMU_ST_MAG_FRESH |
                                RIMU_ST_GYR_CLIP | RIMU_ST_ACC_CLIP));
    chip.reg[LSM6DSM_STATUS_REG] = LSM6DSM_STATUS_TDA;
    QCOMPARE(lsm6dsm_read(&d, &r), RIMU_DRV_OK);
    QCOMPARE(int(r.status & 0x0F), int(RIMU_ST_TEMP_FRESH | RIMU_ST_MAG_FRESH));
  }

  void lsm6dsmAbsentIsAnError() {
    FakeBus b;  // nothing on chip select 2
    lsm6dsm d;
    QCOMPARE(lsm6dsm_init(&d, &b.bus, 2, 4, 250, LSM6DSM_ODR_208HZ), RIMU_DRV_ERR_ID);
  }

  void lsm303agrSwitchesTo4WireAndReads() {
    FakeLsm303agr chip;
    FakeBus b;
    b.chips[7] = &chip;
    lsm303agr d;
    QCOMPARE(lsm303agr_init(&d, &b.bus, 7), RIMU_DRV_OK);
    QCOMPARE(int(chip.reg[LSM303AGR_CFG_REG_C_M]),
             int(LSM303AGR_C_4WSPI | LSM303AGR_C_I2C_DIS | LSM303AGR_C_BDU));
    QCOMPARE(int(chip.reg[LSM303AGR_CFG_REG_A_M]), 0x8C);  // temp. compensation, 100 Hz, continuous
    QCOMPARE(int(chip.reg[LSM303AGR_CFG_REG_B_M]), int(LSM303AGR_B_OFF_CANC));
    // the first write must be the switch to 4-wire SPI: nothing can be read before it
    QVERIFY(!chip.writes.empty());
    QCOMPARE(int(chip.writes.front().first), int(LSM303AGR_CFG_REG_C_M));
    const int16_t m[3] = {-1000, 250, 32767};
    for (int k = 0; k < 3; ++k) put16(chip.reg, uint8_t(LSM303AGR_OUTX_L_REG_M + 2 * k), m[k]);
    rimu_board_raw r{};
    r.status = RIMU_ST_GYR_FRESH;
    chip.reg[LSM303AGR_STATUS_REG_M] = 0;  // no new sample: the last value stays
    QCOMPARE(lsm303agr_read(&d, &r), RIMU_DRV_OK);
    QCOMPARE(r.mag[0], int16_t(0));
    QCOMPARE(int(r.status), int(RIMU_ST_GYR_FRESH));
    chip.reg[LSM303AGR_STATUS_REG_M] = LSM303AGR_STATUS_ZYXDA;
    QCOMPARE(lsm303agr_read(&d, &r), RIMU_DRV_OK);
    for (int k = 0; k < 3; ++k) QCOMPARE(r.mag[k], m[k]);
    QCOMPARE(int(r.status), int(RIMU_ST_GYR_FRESH | RIMU_ST_MAG_FRESH | RIMU_ST_MAG_CLIP));
  }

  void stim300ReceiverPassesDatagramsVerbatim() {
    rimu::stim300::Config cfg;
    rimu::stim300::DatagramValues v{};
    std::vector<std::vector<uint8_t>> got;
    std::vector<uint64_t> when;
    stim300_rx s;
    auto fn = [](void* ctx, const uint8_t* p, size_t n, uint64_t t) {
      auto* self = static_cast<std::pair<decltype(got)*, decltype(when)*>*>(ctx);
      self->first->emplace_back(p, p + n);
      self->second->push_back(t);
    };
    std::pair<decltype(got)*, decltype(when)*> ctx{&got, &when};
    stim300_init(&s, fn, &ctx);
    std::vector<uint8_t> wire = {0x13, 0x37, 0x0D, 0x0A};  // joined mid-datagram
    std::vector<std::vector<uint8_t>> sent;
    for (uint8_t id : {uint8_t(0x93), uint8_t(0x90), uint8_t(0xA7), uint8_t(0x9B)}) {
      uint8_t d[64];
      const size_t n = rimu::stim300::encodeDatagram(id, cfg, v, d, sizeof d);
      QVERIFY(n > 0);
      QCOMPARE(stim300_datagram_length(id), n);
      sent.emplace_back(d, d + n);
    }
    for (size_t i = 0; i < sent.size(); ++i) {
      stim300_trigger(&s, 8000 * (i + 1));
      for (uint8_t c : wire) stim300_byte(&s, c);
      wire.clear();
      for (uint8_t c : sent[i]) stim300_byte(&s, c);
      stim300_byte(&s, 0x0D);  // CR LF terminations
      stim300_byte(&s, 0x0A);
    }
    QCOMPARE(got.size(), sent.size());
    for (size_t i = 0; i < sent.size(); ++i) {
      QCOMPARE(got[i], sent[i]);
      QCOMPARE(when[i], uint64_t(8000 * (i + 1)));
    }
    // a damaged datagram is counted, not passed
    auto bad = sent[0];
    bad[5] ^= 0x40;
    for (uint8_t c : bad) stim300_byte(&s, c);
    QCOMPARE(got.size(), sent.size());
    QCOMPARE(s.crc_errors, 1u);
    QCOMPARE(stim300_crc(sent[0].data(), sent[0].size() - 4), rimu::stim300::datagramCrc(sent[0].data(),
                                                                                   sent[0].size() - 4));
  }
};

QTEST_GUILESS_MAIN(TestFirmwareDrivers)
#include "TestFirmwareDrivers.moc"
