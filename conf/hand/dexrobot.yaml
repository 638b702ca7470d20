name: dexrobot
