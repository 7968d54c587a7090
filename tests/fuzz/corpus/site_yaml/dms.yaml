latitude_deg: 55d45'30"N
height_m: 150
g_mps2: 9.815246
name: Moscow
