name: maniptrans
